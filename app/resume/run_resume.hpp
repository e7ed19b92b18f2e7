// What `run --resume` needs besides the restored simulation (app/resume/simulation_source):
// how many samples a run had taken at a step, and cutting the CSV outputs of the
// interrupted run back to the rows up to the checkpoint, so they continue in place;
// the theta(t) samples of the overlay's plot from the series before the checkpoint.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"

namespace magchain {

// Samples (rows of series.csv) of a run from step 0 through `step`: the initial
// state, every sample_every-th step, and the last step of the run.
std::int64_t samples_through(const RunSetup& setup, std::int64_t step);

// Keeps the header line and the first `rows` complete rows of a CSV file (a cut-off
// last line after a crash goes). Throws std::runtime_error naming the file when it
// has fewer rows.
void keep_csv_rows(const std::string& path, std::int64_t rows);
// The byte offset where keep_csv_rows would cut (it changes nothing; the same error).
std::size_t csv_rows_end(const std::string& path, std::int64_t rows);

// Reads back frames 0 .. frames-1 of the stream at path, the ones an in-place resume
// keeps: throws std::runtime_error naming the first that does not read back (its byte
// offset), before anything is cut. An indexed stream's frames are otherwise checked
// only when played, so a corrupt one would stay in the resumed stream unnoticed.
void check_kept_frames(const std::string& path, std::size_t frames);

// The (t, central_angle) columns of the first `rows` rows of a series.csv (an empty field
// is NaN): the samples a resumed run's overlay plots before its own, so that its theta(t)
// plot shows the whole run as the uninterrupted run's does. Empty when the file is
// missing, lacks those columns, has fewer rows or a field that is not a number.
std::vector<std::pair<double, double>> read_theta_history(const std::string& path,
                                                          std::int64_t rows);

}  // namespace magchain
