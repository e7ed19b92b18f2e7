#include "render/image.hpp"

#include <png.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include "engine/io/output_file.hpp"

namespace magchain {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};

[[noreturn]] void png_fail(png_structp png, png_const_charp message) {
  auto* what = static_cast<std::string*>(png_get_error_ptr(png));
  if (what) *what = message;
  png_longjmp(png, 1);
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image, int level) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4)
    throw std::runtime_error("not a valid image to encode");
  std::vector<std::uint8_t> bytes;
  std::string error;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &error, png_fail, nullptr);
  if (!png) throw std::runtime_error("libpng: out of memory");
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.pixel(0, y));
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("cannot encode the PNG: " + (error.empty() ? std::string("libpng error") : error));
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(p));
        out->insert(out->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

void write_png(const std::string& path, const Image& image, int level) {
  std::vector<std::uint8_t> bytes;
  try {
    bytes = encode_png(image, level);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  // (never a FIFO, socket, device or folder at path: refused by name, engine/io/output_file.hpp)
  std::unique_ptr<std::FILE, FileCloser> file(open_output_file(path, OutputMode::Truncate));
  if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size() || std::fflush(file.get()) != 0 ||
      std::ferror(file.get()))
    throw std::runtime_error(path + ": cannot write the PNG: " + std::strerror(errno));
  std::FILE* f = file.release();
  if (std::fclose(f) != 0) throw std::runtime_error(path + ": cannot write the PNG: " + std::strerror(errno));
}

Image read_png(const std::string& path) {
  png_image img;
  std::memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw std::runtime_error(path + ": cannot read the PNG: " + img.message);
  img.format = PNG_FORMAT_RGBA;
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  if (!png_image_finish_read(&img, nullptr, out.rgba.data(), 0, nullptr)) {
    const std::string why = img.message;
    png_image_free(&img);
    throw std::runtime_error(path + ": cannot read the PNG: " + why);
  }
  return out;
}

ImageDiff compare_images(const Image& a, const Image& b, int threshold) {
  ImageDiff d;
  d.same_size = a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size();
  if (!d.same_size) {
    d.max_channel_diff = 255;
    d.differing_fraction = 1;
    d.psnr = 0;
    return d;
  }
  double sq = 0;
  const std::size_t n = a.rgba.size() / 4;
  for (std::size_t i = 0; i < n; ++i) {
    int worst = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      const int diff = std::abs(int(a.rgba[4 * i + c]) - int(b.rgba[4 * i + c]));
      worst = std::max(worst, diff);
      if (c < 3) sq += double(diff) * double(diff);
    }
    d.max_channel_diff = std::max(d.max_channel_diff, worst);
    if (worst > threshold) ++d.differing;
  }
  d.differing_fraction = n ? double(d.differing) / double(n) : 0.0;
  const double mse = n ? sq / (3.0 * double(n)) : 0.0;
  d.psnr = mse > 0 ? 10.0 * std::log10(255.0 * 255.0 / mse) : std::numeric_limits<double>::infinity();
  return d;
}

Image diff_image(const Image& a, const Image& b, int threshold) {
  const int w = std::min(a.width, b.width), h = std::min(a.height, b.height);
  Image out(std::max(w, 1), std::max(h, 1));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* pa = a.pixel(x, y);
      const std::uint8_t* pb = b.pixel(x, y);
      std::uint8_t* po = out.pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(pa[c]) - int(pb[c])));
      if (worst > threshold) {
        po[0] = 255, po[1] = 0, po[2] = 255;
      } else {
        for (int c = 0; c < 3; ++c)
          po[c] = static_cast<std::uint8_t>(std::min(255, 4 * std::abs(int(pa[c]) - int(pb[c]))));
      }
      po[3] = 255;
    }
  return out;
}

std::string check_tolerance(const ImageDiff& d, const ImageTolerance& t) {
  char buf[320];
  if (!d.same_size) return "image sizes differ";
  std::snprintf(buf, sizeof buf,
                "max channel difference %d (allowed %d), %lld pixels (%.4f %%) differ by more than %d "
                "(allowed %.4f %%), PSNR %.2f dB (required %.1f dB)",
                d.max_channel_diff, t.max_channel_diff, static_cast<long long>(d.differing),
                100.0 * d.differing_fraction, t.channel_threshold, 100.0 * t.max_differing_fraction,
                d.psnr, t.min_psnr);
  const bool ok = d.max_channel_diff <= t.max_channel_diff &&
                  d.differing_fraction <= t.max_differing_fraction && d.psnr >= t.min_psnr;
  return ok ? "" : buf;
}

}  // namespace magchain
