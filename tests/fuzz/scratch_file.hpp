// For the harnesses whose code under test reads a path (as the program does): the input
// written to a file of this process, /tmp/magchain_fuzz_<stem>_<pid><ext>, again for
// each input.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <string>

namespace magchain::fuzz {

// The file's path, or "" when it cannot be written.
inline std::string write_scratch(const std::string& stem, const std::string& ext, const void* data,
                                 std::size_t size) {
  const std::string path = "/tmp/magchain_fuzz_" + stem + "_" + std::to_string(::getpid()) + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return "";
  const bool written = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && written ? path : "";
}

}  // namespace magchain::fuzz
