// The output folders of `run` and `play`: made and checked writable before anything
// runs; a run's folder is locked while the run writes into it.
#pragma once
#include <string>

namespace magchain {

// An exclusive advisory lock on an output folder (flock on the folder itself): held
// while the run goes on, released when this closes its descriptor or the process ends,
// however it ends.
class FolderLock {
 public:
  FolderLock() = default;
  explicit FolderLock(int fd) : fd_(fd) {}
  FolderLock(FolderLock&& o) noexcept;
  FolderLock& operator=(FolderLock&& o) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  int fd_ = -1;
};

// Creates the folder and checks it can be written, before anything runs; then locks it,
// so that a second run or resume into the same folder is refused instead of
// interleaving its files with this one's. Throws std::runtime_error.
// label: how messages name the folder ("--out DIR", or the default folder when no
// --out was given).
FolderLock prepare_output(const std::string& dir, const std::string& label);

// Creates a folder of frames or of an export and checks it can be written. Throws
// std::runtime_error starting with label ("render.frames: DIR", "--out DIR"); in_the_way
// ends the message when a file holds the folder's name.
void prepare_folder(const std::string& label, const std::string& dir,
                    const std::string& in_the_way);

// A new run into a folder that holds an earlier run's outputs: the ones this run would
// not rewrite at once go first, so that a run stopped early never leaves them beside its
// own (summary.json and the movie are written last; bonds.csv and run.mcs only by
// runs with beads and with a stream).
void remove_previous_outputs(const std::string& dir, bool fluid_only, bool stream);

}  // namespace magchain
