#include "app/live/live_routes.hpp"

#include <nlohmann/json.hpp>
#include <string>

#include "app/live/live_input_route.hpp"
#include "app/live/live_session.hpp"
#include "render/image.hpp"

namespace magchain {

namespace {

using json = nlohmann::json;

void no_store(httplib::Response& res) { res.set_header("Cache-Control", "no-store"); }

json counts_json(const InputCounts& c) {
  return {
      {"accepted", c.accepted},       {"malformed", c.malformed}, {"out_of_frame", c.out_of_frame},
      {"unknown_key", c.unknown_key}, {"flood", c.flood},         {"refused", c.refused},
      {"dropped", c.dropped()}};
}

}  // namespace

void add_live_routes(httplib::Server& server, LiveEndpoints& ep) {
  server.Get("/", [&ep](const httplib::Request&, httplib::Response& res) {
    no_store(res);
    res.set_content(ep.page, "text/html; charset=utf-8");
  });
  server.Get("/hello", [&ep](const httplib::Request&, httplib::Response& res) {
    const LiveSeat::Claim c = ep.seat.claim();
    no_store(res);
    res.set_content(json{{"client", c.client},
                         {"control", c.control},
                         {"token", c.control ? json(c.token) : json(nullptr)},
                         {"width", ep.width},
                         {"height", ep.height},
                         {"lossless", ep.lossless}}
                        .dump(),
                    "application/json");
  });
  server.Get("/bye", [&ep](const httplib::Request& q, httplib::Response& res) {
    ep.seat.release(live_param(q, "token"));
    no_store(res);
    res.status = 204;
  });
  server.Get("/frame.jpg", [&ep](const httplib::Request& q, httplib::Response& res) {
    const std::string token = live_param(q, "token");
    if (!token.empty()) (void)ep.seat.controls(token);  // the controller is still there
    std::int64_t after = 0;
    try {
      const std::string a = live_param(q, "after");
      after = a.empty() ? 0 : std::stoll(a);
    } catch (...) {
      res.status = 400;
      res.set_content("after: expected a frame number\n", "text/plain");
      return;
    }
    const PublishedFrame f = ep.frames.wait_newer(after, std::chrono::milliseconds(1000));
    no_store(res);
    if (f.seq <= after || !f.jpeg || f.jpeg->empty()) {
      res.status = 204;
      return;
    }
    res.set_header("X-Frame", std::to_string(f.seq));
    res.set_header("X-Step", std::to_string(f.step));
    res.set_header("X-Paused", f.paused ? "1" : "0");
    res.set_header("X-View", f.view);
    res.set_content(std::string(f.jpeg->begin(), f.jpeg->end()), "image/jpeg");
  });
  server.Get("/frame.png", [&ep](const httplib::Request& q, httplib::Response& res) {
    const std::string token = live_param(q, "token");
    if (!token.empty()) (void)ep.seat.controls(token);  // the controller is still there
    const std::string a = live_param(q, "after");
    std::int64_t after = 0;
    try {
      after = a.empty() ? 0 : std::stoll(a);
    } catch (...) {
      res.status = 400;
      res.set_content("after: expected a frame number\n", "text/plain");
      return;
    }
    const PublishedFrame f = a.empty()
                                 ? ep.frames.newest()
                                 : ep.frames.wait_newer(after, std::chrono::milliseconds(1000));
    no_store(res);
    if (!a.empty() && f.image && f.seq <= after) {
      res.status = 204;
      return;
    }
    if (!f.image) {
      res.status = 503;
      res.set_content("no frame yet\n", "text/plain");
      return;
    }
    const std::vector<std::uint8_t> png = encode_png(*f.image);
    res.set_header("X-Frame", std::to_string(f.seq));
    res.set_header("X-Step", std::to_string(f.step));
    res.set_content(std::string(png.begin(), png.end()), "image/png");
  });
  server.Get("/ui.json", [&ep](const httplib::Request& q, httplib::Response& res) {
    json ui = ep.frames.ui();
    ui["input"] = counts_json(ep.input.counts());
    ui["clients"] = ep.seat.clients();
    ui["control"] = ep.seat.controls(live_param(q, "token"));
    no_store(res);
    res.set_content(ui.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
  });
  server.Get("/input", [&ep](const httplib::Request& q, httplib::Response& res) {
    if (answer_live_input(ep.input, ep.seat, ep.width, ep.height, q, res)) ep.bell.ring();
  });
}

}  // namespace magchain
