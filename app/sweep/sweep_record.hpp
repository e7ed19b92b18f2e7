// The folder of a resumable sweep (`magchain sweep ... --out DIR`, `--resume DIR`):
//   DIR/sweep.json    what was swept: the scenario, its overrides, every scenario key's
//                     value and the search's options (written once, atomically);
//   DIR/trials.jsonl  one JSON line per finished trial (app/sweep_trial.hpp), appended
//                     and fsync'ed as each trial ends, so a sweep killed at any point
//                     loses only the trials in flight; a torn last line (a kill during
//                     the write) is dropped on reading, with a note;
//   DIR/table.csv     the final table, full precision (rewritten at the end of a sweep).
// Only one process writes it: the sweep's coordinator (rank 0).
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/sweep/sweep_trial.hpp"

namespace magchain {

// Refusals and I/O failures; the message names the file (and line or byte offset).
class SweepRecordError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kSweepFormat = "magchain sweep record";
inline constexpr int kSweepFormatVersion = 1;

class SweepRecord {
 public:
  // A new record in DIR (created if missing); refuses a DIR that already holds one.
  static SweepRecord create(const std::filesystem::path& dir, const nlohmann::json& header);
  // An existing record: its header and trials. Refuses a DIR without a readable
  // sweep.json of this format, and a trials.jsonl with a bad line before its last.
  static SweepRecord open(const std::filesystem::path& dir);

  SweepRecord(SweepRecord&& other) noexcept;
  SweepRecord& operator=(SweepRecord&&) = delete;
  ~SweepRecord();

  const nlohmann::json& header() const { return header_; }
  const std::vector<TrialOutcome>& trials() const { return trials_; }
  const std::vector<std::string>& notes() const { return notes_; }
  std::filesystem::path header_path() const { return dir_ / "sweep.json"; }

  // One line, written whole with write(2) and fsync'ed before returning.
  void append(const TrialOutcome& trial);
  // DIR/table.csv, replaced atomically.
  void write_table(const std::string& csv) const;

 private:
  SweepRecord(std::filesystem::path dir, nlohmann::json header);
  void open_log(bool truncate_to_valid, std::uintmax_t valid_bytes);
  std::filesystem::path dir_;
  nlohmann::json header_;
  std::vector<TrialOutcome> trials_;
  std::vector<std::string> notes_;
  int fd_ = -1;
};

// The first difference between the header of this invocation and the recorded one, as
// "KEY is A here, B in FILE"; "" when they agree. Keys: the scenario keys of "params"
// and the search options of "sweep" (named as their command-line options).
std::string header_difference(const nlohmann::json& here, const nlohmann::json& recorded,
                              const std::string& file);

}  // namespace magchain
