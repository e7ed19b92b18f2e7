// Comparing a rendered image with its stored reference (tests/render/references/) within
// the stated tolerance, and telling a blank picture. Shared by the image tests of the
// renderer and of the charts.
//
// Regenerate the references (after an intended change of the pictures):
//   MAGCHAIN_UPDATE_REFERENCES=1 ./build/tests/magchain_render_tests
#pragma once
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>

#include "render/image.hpp"

namespace magchain::reference_images {

namespace fs = std::filesystem;

// The stated tolerance of a reference comparison. OSMesa/llvmpipe renders the same
// bits on every run, so it is tight: a pixel differs when a channel is off by more
// than 2; at most 0.01 % of the pixels (7 of a 320 x 240 image) may differ; PSNR at
// least 50 dB. Moving one bead by one pixel is far outside it (see OnePixelShift).
inline const ImageTolerance kTolerance{2, 1e-4, 50.0, 255};

inline const fs::path kReferences = fs::path(MAGCHAIN_SOURCE_DIR) / "tests" / "render" / "references";

inline bool updating() {
  const char* e = std::getenv("MAGCHAIN_UPDATE_REFERENCES");
  return e && std::string(e) == "1";
}

inline fs::path failure_dir() {
  if (const char* e = std::getenv("MAGCHAIN_FAILURE_DIR")) return e;
  return fs::path(MAGCHAIN_BINARY_DIR) / "render-failures";
}

// Compares with the stored reference (or stores it when updating); on a failure
// writes NAME.actual.png, NAME.expected.png, NAME.diff.png.
inline void expect_matches_reference(const std::string& name, const Image& actual) {
  const fs::path ref = kReferences / (name + ".png");
  if (updating()) {
    fs::create_directories(kReferences);
    write_png(ref.string(), actual, 9);
    std::cout << "updated " << ref << "\n";
    return;
  }
  ASSERT_TRUE(fs::exists(ref)) << ref << " is missing; regenerate with MAGCHAIN_UPDATE_REFERENCES=1";
  const Image expected = read_png(ref.string());
  const ImageDiff d = compare_images(actual, expected, kTolerance.channel_threshold);
  const std::string why = check_tolerance(d, kTolerance);
  std::cout << name << " against its reference: max channel difference " << d.max_channel_diff
            << ", " << d.differing << " pixels beyond " << kTolerance.channel_threshold << ", PSNR "
            << d.psnr << " dB\n";
  if (!why.empty()) {
    const fs::path dir = failure_dir();
    fs::create_directories(dir);
    write_png((dir / (name + ".actual.png")).string(), actual);
    write_png((dir / (name + ".expected.png")).string(), expected);
    write_png((dir / (name + ".diff.png")).string(), diff_image(actual, expected, kTolerance.channel_threshold));
    ADD_FAILURE() << name << ": " << why << "\n  images written to " << dir
                  << "\n  references were made with the Mesa recorded in " << (kReferences / "MESA_VERSION");
  }
}

// A picture is not blank: many colours, and much of it not the background colour.
inline void expect_not_blank(const Image& img) {
  std::set<std::uint32_t> colours;
  std::int64_t off_background = 0;
  const std::uint8_t* bg = img.pixel(img.width / 2, 1);  // never mind: counted against the corner too
  (void)bg;
  const std::uint8_t* corner = img.pixel(img.width - 1, 0);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.pixel(x, y);
      colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
      if (p[0] != corner[0] || p[1] != corner[1] || p[2] != corner[2]) ++off_background;
    }
  EXPECT_GE(colours.size(), 16u) << "too few colours: a blank frame?";
  EXPECT_GE(static_cast<double>(off_background) / (img.width * img.height), 0.05) << "mostly background";
}

}  // namespace magchain::reference_images
