#include "app/resume/resume_frames.hpp"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "engine/chain_diagnostics.hpp"
#include "engine/io/state_stream_reader.hpp"

namespace magchain {

namespace {

// The last 12 bytes of every PNG: the empty IEND chunk and its CRC.
bool ends_like_a_png(const std::filesystem::path& p) {
  static constexpr std::array<unsigned char, 12> kIend{0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  if (size < 12 + 8) return false;
  in.seekg(size - 12);
  std::array<unsigned char, 12> tail{};
  in.read(reinterpret_cast<char*>(tail.data()), 12);
  return in && tail == kIend;
}

}  // namespace

std::vector<std::int64_t> missing_frames(const std::string& frames_dir, std::int64_t kept) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(frames_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && name.size() > 9 && name.compare(name.size() - 9, 9, ".png.part") == 0)
      fs::remove(e.path(), ec);
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t k = 0; k < kept; ++k)
    if (!ends_like_a_png(fs::path(frames_dir) / frame_file_name(k))) missing.push_back(k);
  return missing;
}

RerenderResult rerender_frames(FramePipeline& pipeline, const KeptFrames& kept,
                               const std::vector<std::int64_t>& missing) {
  RerenderResult res;
  if (missing.empty()) return res;
  if (!kept.renderable) {
    res.lost = missing;
    return res;
  }
  stream::StateStreamReader reader(kept.stream);
  // The stream's frames by the step they hold (output.stream_every, or frames dropped).
  std::map<std::int64_t, std::size_t> by_step;
  for (std::size_t j = 0; j < reader.frames() && static_cast<std::int64_t>(j) < kept.kept_stream_frames; ++j)
    by_step.emplace(reader.entries()[j].step, j);
  for (const std::int64_t k : missing) {
    const std::int64_t sample = k * kept.frame_every;
    const auto it = by_step.find(std::min(sample * kept.sample_every, kept.steps));
    if (it == by_step.end()) {
      res.lost.push_back(k);
      continue;
    }
    FrameJob job;
    job.index = k;
    job.snapshot = reader.read(it->second).snapshot;
    job.info = kept.base;
    const ChainGeometry g = analyze_chain(job.snapshot.beads.x, job.snapshot.beads.radius,
                                          job.snapshot.field_phase, kept.base.breakup_gap);
    job.info.fragments = g.fragments;
    job.info.central_angle = g.central_angle;
    job.info.steps_per_second = std::numeric_limits<double>::quiet_NaN();
    const auto upto = static_cast<std::size_t>(sample) + 1;
    if (upto <= kept.history.size()) {
      job.info.central_angle = kept.history[upto - 1].second;  // as the run showed it
      for (; res.history_fed < upto; ++res.history_fed) job.history.push_back(kept.history[res.history_fed]);
    }
    if (!pipeline.submit(std::move(job))) throw std::runtime_error("the renderer stopped");
    ++res.rendered;
  }
  return res;
}

}  // namespace magchain
