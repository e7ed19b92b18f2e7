// The HTTP server of `magchain serve`: cpp-httplib's request parsing and routing behind a
// connection loop of its own, which holds against slow, idle and malformed clients.
//
// cpp-httplib (Debian 0.11) gives each connection a thread of a fixed pool of 8 and only
// a per-read timeout: 8 clients sending a byte every few seconds (a slowloris) or just
// holding connections open starve every other request, a POST without a body waits for
// the read timeout, and bytes that are no HTTP (a TLS hello, NULs) get no answer. Here:
//  - a listen backlog of kBacklog, a pool of kThreads threads, of which at most kMaxConnections
//  serve connections at
//    once; a connection beyond that is answered 503 at once and closed;
//  - a deadline for reading each request (kRequestSeconds from its first wait, however
//    slowly the bytes come), a read timeout per wait (kReadSeconds), an idle timeout
//    between requests (kIdleSeconds) and a deadline for writing each answer;
//  - the request's head checked byte by byte as it is read: a control byte (NUL, a TLS
//    hello's 0x16...) or a head beyond kMaxHeadBytes is answered 400 at once; a method
//    other than GET and HEAD is answered 405 (Allow: GET, HEAD) before any body is read;
//    a Content-Length that is no number, or a body on GET/HEAD, or Transfer-Encoding is
//    answered 400; each of these closes the connection.
// answer() runs the same loop over bytes in memory: the tests and the fuzz harness feed
// it raw requests without a socket.
#pragma once
#include <httplib.h>

#include <atomic>
#include <string>
#include <string_view>

namespace magchain {

class GuardedHttpServer : public httplib::Server {
 public:
  static constexpr int kMaxConnections = 64;
  static constexpr int kThreads = kMaxConnections + 8;
  static constexpr double kRequestSeconds = 5;
  static constexpr double kReadSeconds = 2;
  static constexpr double kIdleSeconds = 2;
  static constexpr double kWriteSeconds = 30;  // one whole answer
  static constexpr std::size_t kMaxHeadBytes = 16384;
  static constexpr int kRequestsPerConnection = 100;

  static constexpr int kBacklog = 256;

  GuardedHttpServer();

  // Binds host:port (0: any free port) and listens with a backlog of kBacklog (cpp-httplib
  // listens with 5: a burst of connections beyond it waits for SYN retries of a second or
  // more before the limits above can even see it). The port, or -1.
  int bind_and_listen(const std::string& host, int port);
  // The refusal when bind_and_listen fails, naming --host and --port.
  static std::string listen_error(const std::string& host, int port);
  // bind_and_listen, printing the refusal on stderr when it fails (then <= 0).
  int bind_and_listen_or_say(const std::string& host, int port);

  // The bytes the server answers to `request` (one connection's worth of bytes: one or
  // more requests), as it would over a socket, without one.
  std::string answer(std::string_view request);

  // Connections being served now (the tests).
  int active_connections() const { return active_.load(); }

  class GuardedStream;  // (app/serve/guarded_http_server.cpp)

 private:
  bool process_and_close_socket(socket_t sock) override;
  // Serves requests on one connection until it closes, fails, times out or is refused.
  void serve_connection(GuardedStream& stream);

  std::atomic<int> active_{0};
};

}  // namespace magchain
