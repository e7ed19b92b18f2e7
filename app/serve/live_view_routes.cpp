#include "app/serve/live_view_routes.hpp"

#include "app/serve/html_escape.hpp"

namespace magchain {

std::string live_view_page(const std::string& stream) {
  return "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>magchain: " +
         html_escape(stream) +
         "</title>\n<style>body{background:#111;color:#ddd;font:14px sans-serif;margin:1em}"
         "img{max-width:100%;display:block;margin-top:.5em}</style></head>\n<body><div "
         "id=\"s\">waiting for the "
         "first frame</div><img id=\"f\" alt=\"the newest frame\">\n<script>\nlet shown = -1;\n"
         "async function poll() {\n  try {\n    const s = await (await fetch('status.json', "
         "{cache: 'no-store'})).json();\n"
         "    document.getElementById('s').textContent = s.frame < 0 ? 'waiting for the first "
         "frame' :\n"
         "      `${s.stream}: frame ${s.frame} of ${s.frames}, t = ${s.t}, step ${s.step}` +\n"
         "      (s.indexed ? ' (the run is done)' : s.writer_gone ? ' (its writer is gone)' : "
         "'');\n"
         "    if (s.frame >= 0 && s.frame !== shown) { shown = s.frame; "
         "document.getElementById('f').src = 'frame.png?k=' + s.frame; }\n"
         "  } catch (e) { document.getElementById('s').textContent = 'magchain serve does not "
         "answer'; }\n"
         "  setTimeout(poll, 500);\n}\npoll();\n</script></body></html>\n";
}

void add_live_view_routes(httplib::Server& server, Newest& newest, const std::string& html) {
  server.Get("/", [html](const httplib::Request&, httplib::Response& res) {
    res.set_content(html, "text/html; charset=utf-8");
  });
  server.Get("/frame.png", [&newest](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(newest.m);
    res.set_header("Cache-Control", "no-store");
    if (newest.png.empty()) {
      res.status = 503;
      res.set_content("no frame yet\n", "text/plain");
      return;
    }
    res.set_content(newest.png, "image/png");
  });
  server.Get("/status.json", [&newest](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(newest.m);
    res.set_header("Cache-Control", "no-store");
    res.set_content(newest.status.dump(), "application/json");
  });
}

}  // namespace magchain
