// The header of the stream of a run: model, scenario text, the output.* storage
// choices, the run facts a reader needs (omega, Eq. 27's w_c, gaps, dt, box) and,
// for sph, the particles of each bead.
#pragma once
#include <string>

#include "engine/io/stream_format.hpp"
#include "engine/simulation.hpp"

namespace magchain::stream {

// scenario: the scenario's TOML as run. Throws ParamException naming the output.* key
// when the storage choice cannot apply.
StreamHeader run_stream_header(const Simulation& sim, const std::string& scenario);

}  // namespace magchain::stream
