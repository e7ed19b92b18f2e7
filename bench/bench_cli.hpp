// Command-line parsing shared by the benchmarks (CLI11): a parse that maps --help to
// exit 0 and a bad option or value to exit 2 with CLI11's message naming it, and the
// ranges the benchmarks' counts and sizes are checked against.
#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace magchain::bench {

// Parses argv; returns -1 to go on, else the exit code (0 after --help, 2 on bad input).
inline int parse_or_exit(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return -1;
}

// A comma-separated list option, each value checked.
template <class T>
CLI::Option* add_list(CLI::App& app, const std::string& name, std::vector<T>& values,
                      const std::string& doc, const CLI::Validator& check) {
  return app.add_option(name, values, doc + ", comma-separated")->delimiter(',')->check(check);
}

inline const CLI::Range kCount(1, 100000000);         // steps, frames, repetitions, threads
inline const CLI::Range kLength(1e-3, 1e4);           // lengths in bead radii
inline const CLI::Range kNonNegative(0.0, 1e6);       // e.g. a skin in dx

}  // namespace magchain::bench
