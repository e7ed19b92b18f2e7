#include "app/live/live_input_route.hpp"

#include <nlohmann/json.hpp>

namespace magchain {

std::string live_param(const httplib::Request& q, const char* key) {
  return q.has_param(key) ? q.get_param_value(key) : std::string();
}

bool answer_live_input(LiveInputQueue& input, LiveSeat& seat, int width, int height,
                       const httplib::Request& q, httplib::Response& res) {
  res.set_header("Cache-Control", "no-store");
  if (!seat.controls(live_param(q, "token"))) {
    input.count_refused();
    res.status = 403;
    res.set_content(
        nlohmann::json{{"ok", false},
                       {"error", "this client does not control the session (viewing only)"}}
            .dump(),
        "application/json");
    return false;
  }
  input.push_batch(live_param(q, "e"), width, height);
  res.set_content(R"({"ok":true})", "application/json");
  return true;
}

}  // namespace magchain
