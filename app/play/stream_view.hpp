// A state stream's frames rendered again (`play --out`, `serve`): the render settings
// (the stream's [render] section, then --set render.*, then the view options), what a
// frame shows besides its snapshot (from the stream's header), and a frame's chain
// geometry (central angle, fragments) as the run's diagnostics computed it.
#pragma once
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "app/commands/commands.hpp"
#include "app/scenario/scenario_loader.hpp"
#include "engine/chain_diagnostics.hpp"
#include "engine/io/state_stream_reader.hpp"
#include "engine/io/stream_format.hpp"
#include "render/renderer.hpp"

namespace magchain {

// Throws ScenarioError (messages name the option or --set key) or std::runtime_error for
// an override of a key other than render.* (the run is recorded).
Scenario stream_render_scenario(const stream::StreamHeader& h, const std::string& stream_path,
                                const ViewOptions& view, const std::vector<std::string>& overrides);

// The same with its errors printed on stderr: false on bad input (exit 2).
bool stream_render_scenario_or_say(const stream::StreamHeader& h, const std::string& stream_path,
                                   const ViewOptions& view, const std::vector<std::string>& overrides,
                                   Scenario& scenario);

FrameInfo stream_frame_info(const stream::StreamHeader& h);

// Opens the stream at path. With `wait` (a run may not have created it yet) it tries again
// every 50 ms for up to timeout seconds, or until `stop` is set. Throws std::runtime_error
// whose message starts with the path and, having waited, says how long.
std::unique_ptr<stream::StateStreamReader> open_stream(const std::string& path, bool wait, double timeout,
                                                       const std::atomic<bool>& stop);

ChainGeometry frame_geometry(const Snapshot& s, const FrameInfo& info);

}  // namespace magchain
