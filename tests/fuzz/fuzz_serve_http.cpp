// libFuzzer harness: the HTTP side of `magchain serve` (app/serve/): the guarded
// connection loop and the live view's routes, fed one connection's raw bytes without a
// socket (GuardedHttpServer::answer). Every input gets an answer or a closed
// connection; a crash, a sanitizer report or a hang (libFuzzer's -timeout) is a finding.
// cpp-httplib itself is Debian's compiled library, not instrumented: the coverage
// libFuzzer reports is that of magchain's code around it.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "app/serve/guarded_http_server.hpp"
#include "app/serve/live_view_routes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static magchain::Newest newest;
  static magchain::GuardedHttpServer* server = [] {
    newest.png = std::string("\x89PNG\r\n\x1a\n", 8);
    newest.status = {{"stream", "run.mcs"}, {"frame", 3}, {"frames", 4}};
    auto* s = new magchain::GuardedHttpServer;
    magchain::add_live_view_routes(*s, newest, magchain::live_view_page("run/<run>.mcs"));
    return s;
  }();
  (void)server->answer(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
