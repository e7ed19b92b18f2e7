#include "app/report/movie.hpp"

#include <fmt/core.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "app/pipeline/frame_pipeline.hpp"
#include "engine/io/output_file.hpp"

extern "C" char** environ;

namespace magchain {

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string all = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= all.size()) {
    const std::size_t end = all.find(':', start);
    const std::string dir =
        all.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

std::int64_t encode_movie(const std::string& ffmpeg, const std::string& dir, double fps,
                          std::int64_t frames) {
  for (std::int64_t k = 0; k < frames; ++k)
    if (!std::filesystem::exists(dir + "/frames/" + frame_file_name(k)))
      throw std::runtime_error("render.movie: " + dir + "/frames/" + frame_file_name(k) +
                               " is missing (of " + std::to_string(frames) + " frames); no movie");
  const std::string tmp = dir + "/movie.tmp.mp4", out = dir + "/movie.mp4";
  // ffmpeg would block on a FIFO there or write into a device: both names must be
  // regular files (or absent) first.
  require_regular_or_absent(out);
  prepare_output_file(tmp, OutputMode::Truncate);
  std::vector<std::string> args = {ffmpeg,       "-y",
                                   "-loglevel",  "error",
                                   "-framerate", fmt::format("{}", fps),
                                   "-i",         dir + "/frames/frame_%06d.png",
                                   "-frames:v",  std::to_string(frames),
                                   "-c:v",       "libx264",
                                   "-preset",    "veryfast",
                                   "-pix_fmt",   "yuv420p",
                                   "-vf",        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                   tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("render.movie: cannot start " + ffmpeg);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("render.movie: ffmpeg failed (status " + std::to_string(status) +
                             "); the frames are in " + dir + "/frames");
  }
  rename_output(tmp, out);
  return frames;
}

}  // namespace magchain
