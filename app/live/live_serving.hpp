// The frame of both `magchain live` sessions (the engine's, app/live/live_session, and a
// stream's playback, app/live/playback_session): the render loop on the calling thread,
// the HTTP server listening on a thread of its own, Ctrl-C (SIGINT) and SIGTERM ending
// the loop; at the end the frames closed (waiting requests answered), the server stopped
// and joined, the signal handlers restored.
#pragma once
#include <atomic>
#include <functional>

namespace magchain {

class GuardedHttpServer;
class LiveFrames;

// session(stop, listen): builds the session, calls listen() once it is ready for requests
// (the server then answers them), runs the loop until `stop` and returns the exit code.
// An exception from it is printed and gives kExitFailure.
using ServedSession =
    std::function<int(const std::atomic<bool>& stop, const std::function<void()>& listen)>;
int serve_live_session(GuardedHttpServer& server, LiveFrames& frames, const ServedSession& session);

}  // namespace magchain
