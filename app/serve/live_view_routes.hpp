// What `magchain serve` answers (app/commands/cmd_serve.cpp renders, this serves):
//   /             a page showing the newest frame, refreshed as new ones arrive
//   /frame.png    the newest frame
//   /status.json  which frame that is, the stream's frame count, whether the run is done
#pragma once
#include <httplib.h>

#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

namespace magchain {

// The newest rendered frame, shared with the server's threads.
struct Newest {
  std::mutex m;
  std::string png;  // bytes
  nlohmann::json status;
};

// The page of a stream (its name HTML-escaped).
std::string live_view_page(const std::string& stream);

// The server's three answers: the page, the newest frame, its status.
void add_live_view_routes(httplib::Server& server, Newest& newest, const std::string& html);

}  // namespace magchain
