#include "app/run/output_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "engine/io/output_file.hpp"

namespace magchain {

FolderLock::FolderLock(FolderLock&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}

FolderLock& FolderLock::operator=(FolderLock&& o) noexcept {
  std::swap(fd_, o.fd_);
  return *this;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

FolderLock prepare_output(const std::string& dir, const std::string& label) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // The folders this makes, innermost first: a folder that cannot be made leaves none of
  // its parents behind either.
  std::vector<fs::path> made;
  for (fs::path p = dir; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) made.push_back(p);
  fs::create_directories(dir, ec);
  if (ec) {
    const std::string why = ec.message();
    for (const auto& p : made) fs::remove(p, ec);  // (only empty folders go)
    throw std::runtime_error(label + ": cannot create the folder: " + why);
  }
  const std::string probe = dir + "/.magchain-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw std::runtime_error(label + ": the folder is not writable");
  }
  fs::remove(probe, ec);
  // An output file's name taken by a folder would fail the run at its end (the summary); a
  // FIFO, socket or device there is never written into (engine/io/output_file.hpp).
  for (const char* name :
       {"summary.json", "scenario.toml", "series.csv", "bonds.csv", "run.mcs", "movie.mp4"}) {
    const std::string kind = non_regular_kind(dir + "/" + name);
    if (!kind.empty())
      throw std::runtime_error(label + ": " + name + " is " + kind +
                               ", where the run writes a file");
  }
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  FolderLock held(fd);
  if (fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK)
    throw std::runtime_error(label +
                             ": another magchain run is writing into this folder; "
                             "wait for it to end or give another --out");
  // (A file system without flock leaves the folder unlocked.)
  return held;
}

void prepare_folder(const std::string& label, const std::string& dir,
                    const std::string& in_the_way) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw std::runtime_error(label + ": cannot create the folder" +
                             (ec ? ": " + ec.message() : in_the_way));
  const std::string probe = dir + "/.magchain-write-test";
  {
    std::ofstream out(probe);
    if (!out) throw std::runtime_error(label + ": the folder is not writable");
  }
  fs::remove(probe, ec);
}

void remove_previous_outputs(const std::string& dir, bool fluid_only, bool stream) {
  std::error_code ec;
  std::vector<std::string> stale = {"summary.json", "movie.mp4"};
  if (fluid_only) stale.push_back("bonds.csv");
  if (!stream) stale.push_back("run.mcs");
  for (const auto& f : stale) std::filesystem::remove(dir + "/" + f, ec);
}

}  // namespace magchain
