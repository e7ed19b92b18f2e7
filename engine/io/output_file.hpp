// Opening the files the program writes, so that what already stands at an output path
// is only ever a regular file: a FIFO, socket, device node or folder there is refused by
// name, instead of blocking the program (a FIFO without a reader), writing into a device
// or renaming a temporary file over a device node. Every output path of the program (a
// run's files and frames, play --out, step's save and render, sweep --out, theory --ode)
// goes through here.
#pragma once
#include <cstdio>
#include <string>

namespace magchain {

// What stands at path when it is not a regular file ("a FIFO (named pipe)", "a socket",
// "a character device", "a block device", "a folder", ...); "" when nothing is there or a
// regular file is (symbolic links are followed: a link to a regular file is one).
std::string non_regular_kind(const std::string& path);

// Throws std::runtime_error "PATH: is a FIFO (named pipe), not a regular file: refusing
// to write there" when something other than a regular file stands at path.
void require_regular_or_absent(const std::string& path);

enum class OutputMode { Truncate, Append };

// Opens path for writing (created 0644 when absent) without ever blocking: the path is
// checked first (nothing is opened when a non-regular file stands there), then opened
// with O_NONBLOCK and checked again on the open descriptor (a FIFO or device put there
// between the two is closed unwritten), then O_NONBLOCK is cleared. Throws
// std::runtime_error naming the path. Returns a descriptor (close-on-exec).
int open_output_fd(const std::string& path, OutputMode mode);
// The same as a stdio stream ("wb" or "ab"); the caller fcloses it.
std::FILE* open_output_file(const std::string& path, OutputMode mode);

// Makes path a regular file (creating or truncating it) as open_output_fd does, for
// writers that then open it by name (std::ofstream): the name is then a regular file.
void prepare_output_file(const std::string& path, OutputMode mode);

// Renames tmp over path unless something other than a regular file stands at path (then
// tmp is removed and std::runtime_error names path).
void rename_output(const std::string& tmp, const std::string& path);

}  // namespace magchain
