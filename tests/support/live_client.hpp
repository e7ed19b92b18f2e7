// What the `magchain live` tests send and read over HTTP, as the page does: a widget of
// /ui.json by its id, a batch of input events on /input, and one pointer event as JSON.
#pragma once
#include <httplib.h>

#include <nlohmann/json.hpp>
#include <string>

namespace magchain::live_client {

inline nlohmann::json widget(const nlohmann::json& ui, const std::string& id) {
  for (const auto& w : ui["widgets"])
    if (w["id"] == id) return w;
  return nlohmann::json();
}

// The answer's status (-1: no answer).
inline int send(httplib::Client& c, const std::string& token, const std::string& batch) {
  const std::string path =
      "/input?token=" + token + "&e=" + httplib::detail::encode_query_param(batch);
  auto r = c.Get(path.c_str());
  return r ? r->status : -1;
}

inline std::string pointer(const char* type, double x, double y) {
  return std::string(R"({"t":")") + type + R"(","b":0,"x":)" + std::to_string(x) + R"(,"y":)" +
         std::to_string(y) + "}";
}

}  // namespace magchain::live_client
