// `magchain play --info`: a state stream's header and index, as text or JSON.
#pragma once
#include <nlohmann/json.hpp>

#include "engine/io/state_stream_reader.hpp"

namespace magchain {

// The header (model, beads, fluid storage, setup), the index (offset, size, t, step,
// checkpoint of every frame) and the scenario.
nlohmann::json info_json(const stream::StateStreamReader& r);
void print_info(const stream::StateStreamReader& r);

}  // namespace magchain
