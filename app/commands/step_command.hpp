// The command lines of `magchain step` (app/commands/cmd_step.cpp), parsed and checked
// before anything is asked of the engine: the words of a line, each command's arguments,
// a render's options as render.* overrides. Pure: no engine, no files (the fuzz harness
// tests/fuzz/fuzz_step_command.cpp feeds it lines).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace magchain {

struct StepCommand {
  enum class Kind {
    Step,
    RunTo,
    Frame,
    Render,
    SetOmega,
    SetRender,
    Status,
    Save,
    Help,
    Quit,
    Invalid
  };
  Kind kind = Kind::Invalid;
  std::string name;        // the command's word (the reply's "cmd"; empty when the line had none)
  std::string error;       // Invalid: the reply's error
  std::int64_t steps = 1;  // step
  double number = 0;       // run-to: the time; set omega[_ratio]: the value
  bool ratio = false;      // set omega_ratio
  std::string path;        // render, save
  std::vector<std::string> overrides;  // render: its options as render.* overrides; set: KEY=VALUE
  std::string key, value;              // set: as given
};

// Splits a line into words; "double quotes" keep spaces, \" and \\ escape. error: an
// unterminated quote.
std::vector<std::string> step_words(const std::string& line, std::string& error);

// One line (not blank, not a # comment) as a command.
StepCommand parse_step_command(const std::string& line);

}  // namespace magchain
