// What `run --resume` needs besides the restored simulation (app/simulation_source):
// how many samples a run had taken at a step, and cutting the CSV outputs of the
// interrupted run back to the rows up to the checkpoint, so they continue in place.
#pragma once
#include <cstdint>
#include <string>

#include "engine/simulation.hpp"

namespace magchain {

// Samples (rows of series.csv) of a run from step 0 through `step`: the initial
// state, every sample_every-th step, and the last step of the run.
std::int64_t samples_through(const RunSetup& setup, std::int64_t step);

// Keeps the header line and the first `rows` complete rows of a CSV file (a cut-off
// last line after a crash goes). Throws std::runtime_error naming the file when it
// has fewer rows.
void keep_csv_rows(const std::string& path, std::int64_t rows);

}  // namespace magchain
