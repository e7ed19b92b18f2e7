// The files of `magchain run`: the series (CSV, one row per sample, streamed and
// flushed as the run goes) and the summary (JSON, written at the end through a
// temporary file and a rename, so a reader never sees half of it).
#pragma once
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "engine/chain_run.hpp"

namespace magchain {

// Flushes a CSV file; a failed write (a full disk) throws std::runtime_error naming it.
void flush_or_throw(std::ofstream& out, const std::string& path);

// A CSV file of a run, opened for writing with its header, or with append (run --resume)
// continued without it; throws std::runtime_error naming the file when it cannot be
// opened, and flush() when it cannot be written.
class CsvFile {
 public:
  CsvFile(const std::string& path, bool append, const std::string& header);
  void flush() { flush_or_throw(out_, path_); }

 protected:
  std::string path_;
  std::ofstream out_;
};

// series.csv of a fluid-only run (no beads): the state of the fluid per sample.
class FluidSeriesWriter : public CsvFile {
 public:
  explicit FluidSeriesWriter(const std::string& path, bool append = false);
  void write(double t, std::int64_t step, const FluidSummary& f);
};
const char* fluid_series_header();

// bonds.csv: per sample, the lag behind B and the surface gap of every bond, in chain
// order (bond k joins the k-th and (k+1)-th bead along the chain); empty while broken.
class BondWriter : public CsvFile {
 public:
  BondWriter(const std::string& path, int beads, bool append = false);
  void write(const ChainSample& s);

 private:
  int bonds_;
};

class SeriesWriter : public CsvFile {
 public:
  explicit SeriesWriter(const std::string& path, bool append = false);
  void write(const ChainSample& s, std::int64_t substeps);
};

// The header of series.csv, in column order.
const char* series_header();

// The clamps that acted (StepStats' warning counters), for summary.json and the `step`
// protocol's status reply: counts of base steps of this process (a resumed run counts
// from its checkpoint: the counters are not in checkpoints), all zero in a run where no
// clamp acted.
nlohmann::json warnings_json(const StepStats& stats);
// The run's console line about them ("  warnings: ..."), or "" when no clamp acted.
std::string warnings_line(const StepStats& stats);

nlohmann::json run_summary(const Simulation& sim, const ChainRunResult& result, double wall_seconds,
                           bool interrupted);

// Writes text to path atomically (path.tmp, then rename). Throws std::runtime_error.
void write_file_atomically(const std::string& path, const std::string& text);

// Removes the files frame_*<extension> of a folder (the PNG frames of `run`, the VTK
// frames of `play --vtk`), so that a new run or export is not mixed with an earlier one's;
// with `from`, only those numbered from it on (a run resumed in place that ends sooner).
void remove_numbered_frames(const std::string& dir, const std::string& extension,
                            std::int64_t from = 0);

}  // namespace magchain
