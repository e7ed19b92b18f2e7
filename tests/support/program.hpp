// Running the built program through the shell from a test: the exit code, standard output
// (through a pipe) and standard error (through a file), for the tests that check what the
// program says and writes.
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/support/files.hpp"

namespace magchain::test {

struct ProgramResult {
  int code = -1;  // exit status; -1 when the program did not exit normally
  std::string out, err;
};

// s in single quotes, for a shell command line.
inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The exit code of the shell command `cmd` (-1: it did not exit normally).
inline int shell_exit_code(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Runs the shell command `cmd` with its standard error sent to `err_file`.
inline ProgramResult run_shell(const std::string& cmd, const std::filesystem::path& err_file) {
  const std::string full = cmd + " 2>" + shell_quote(err_file.string());
  ProgramResult r;
  FILE* pipe = popen(full.c_str(), "r");
  if (!pipe) {
    ADD_FAILURE() << "popen failed: " << full;
    return r;
  }
  char chunk[4096];
  std::size_t n = 0;
  while ((n = fread(chunk, 1, sizeof chunk, pipe)) > 0) r.out.append(chunk, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_file);
  return r;
}

// Runs the shell command `cmd` with its standard output and error sent to files (for a
// program whose output a pipe would change, or one that must not block on a reader).
inline ProgramResult run_shell_to_files(const std::string& cmd,
                                        const std::filesystem::path& out_file,
                                        const std::filesystem::path& err_file) {
  const std::string full =
      cmd + " >" + shell_quote(out_file.string()) + " 2>" + shell_quote(err_file.string());
  const int status = std::system(full.c_str());
  ProgramResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out_file);
  r.err = slurp(err_file);
  return r;
}

// The result as a failure message shows it.
inline std::string describe(const ProgramResult& r) {
  return "exit " + std::to_string(r.code) + "\n--- stdout\n" + r.out + "--- stderr\n" + r.err;
}

}  // namespace magchain::test
