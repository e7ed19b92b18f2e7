#include "app/serve/guarded_http_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace magchain {

namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point after(double seconds) {
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// Milliseconds left until t, at most cap seconds (0: t has passed).
int millis_until(Clock::time_point t, double cap) {
  const double left = std::chrono::duration<double>(t - Clock::now()).count();
  return static_cast<int>(std::max(0.0, std::min(left, cap)) * 1e3);
}

std::string canned(int status, const char* reason, const std::string& body,
                   const char* extra = "") {
  return "HTTP/1.1 " + std::to_string(status) + " " + reason +
         "\r\nContent-Type: text/plain\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n" + extra + "\r\n" + body;
}

}  // namespace

// A connection's bytes, handed to cpp-httplib as it reads them, with the request's head
// checked on the way and a deadline on reading and writing each request.
class GuardedHttpServer::GuardedStream : public httplib::Stream {
 public:
  using httplib::Stream::write;
  // A new request: its deadlines, and the check of its head from its first byte.
  void start_request() {
    read_deadline_ = after(kRequestSeconds);
    write_deadline_ = after(kRequestSeconds + kWriteSeconds);
    in_head_ = true;
    in_request_line_ = true;
    line_.clear();
    head_bytes_ = 0;
    line_length_ = 0;
    close_after_ = false;
  }
  bool refused() const { return refused_; }
  bool close_after() const { return close_after_; }
  void close_after_this() { close_after_ = true; }

  // Answers `response` and refuses the rest of the connection (reads fail, cpp-httplib's
  // own answer is dropped).
  void refuse(const std::string& response) {
    if (refused_) return;
    refused_ = true;
    write_deadline_ = std::min(write_deadline_, after(1.0));
    raw_write_all(response.data(), response.size());
  }

  // Whether a byte comes within `seconds` (the first of a request).
  bool wait_readable(double seconds) { return pos_ < len_ || transport_wait_readable(seconds); }

  bool is_readable() const override {
    return pos_ < len_ || const_cast<GuardedStream*>(this)->transport_wait_readable(0);
  }
  bool is_writable() const override { return !refused_; }

  ssize_t read(char* ptr, size_t size) override {
    if (refused_ || size == 0) return -1;
    if (pos_ == len_) {
      pos_ = len_ = 0;
      const ssize_t got = transport_read(buf_, sizeof buf_, read_deadline_);
      if (got <= 0) return -1;
      len_ = static_cast<std::size_t>(got);
    }
    const std::size_t n = std::min(size, len_ - pos_);
    for (std::size_t i = 0; i < n && in_head_; ++i)
      if (!check_head_byte(buf_[pos_ + i])) return -1;
    std::memcpy(ptr, buf_ + pos_, n);
    pos_ += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (refused_) return static_cast<ssize_t>(size);  // (already answered)
    return raw_write_all(ptr, size) ? static_cast<ssize_t>(size) : -1;
  }

 protected:
  // The transport: read at most n bytes by `deadline` (and within the read timeout);
  // write all n bytes by `deadline`.
  virtual ssize_t transport_read(char* p, std::size_t n, Clock::time_point deadline) = 0;
  virtual bool transport_write(const char* p, std::size_t n, Clock::time_point deadline) = 0;
  virtual bool transport_wait_readable(double seconds) = 0;

 private:
  bool raw_write_all(const char* p, std::size_t n) {
    return transport_write(p, n, write_deadline_);
  }

  // One byte of the request's head; false (and the connection answered and refused)
  // when the head cannot be a request this server takes.
  bool check_head_byte(char ch) {
    const auto c = static_cast<unsigned char>(ch);
    if (++head_bytes_ > kMaxHeadBytes) {
      refuse(canned(431, "Request Header Fields Too Large",
                    "the request's head is over " + std::to_string(kMaxHeadBytes) + " bytes\n"));
      return false;
    }
    const bool control = (c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f;
    if (control || (in_request_line_ && (c >= 0x80 || c == '\t'))) {
      refuse(canned(400, "Bad Request",
                    "not an HTTP request: byte " + std::to_string(c) + " in its head\n"));
      return false;
    }
    if (c != '\n') {
      if (in_request_line_) line_ += ch;
      if (c != '\r') ++line_length_;
      return true;
    }
    if (in_request_line_) {
      in_request_line_ = false;
      line_length_ = 0;
      return check_request_line();
    }
    if (line_length_ == 0) in_head_ = false;  // the empty line that ends the head
    line_length_ = 0;
    return true;
  }

  // "METHOD target HTTP/x.y": GET and HEAD are served; another method is answered 405
  // at once, before its headers and body; a line that is no request, 400.
  bool check_request_line() {
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    const std::size_t sp = line_.find(' ');
    const std::string method = line_.substr(0, sp);
    const bool token = !method.empty() && std::all_of(method.begin(), method.end(), [](char m) {
      return (m >= 'A' && m <= 'Z') || m == '-' || m == '_';
    });
    if (!token || sp == std::string::npos || line_.find(" HTTP/", sp) == std::string::npos) {
      refuse(canned(400, "Bad Request", "not an HTTP request line\n"));
      return false;
    }
    if (method != "GET" && method != "HEAD") {
      refuse(canned(405, "Method Not Allowed", method + " is not served here: only GET and HEAD\n",
                    "Allow: GET, HEAD\r\n"));
      return false;
    }
    return true;
  }

  char buf_[4096];
  std::size_t pos_ = 0, len_ = 0;
  Clock::time_point read_deadline_ = Clock::now(), write_deadline_ = Clock::now();
  bool in_head_ = true, in_request_line_ = true, refused_ = false, close_after_ = false;
  std::string line_;
  std::size_t head_bytes_ = 0, line_length_ = 0;
};

namespace {

thread_local GuardedHttpServer::GuardedStream* t_stream = nullptr;

class SocketGuardedStream : public GuardedHttpServer::GuardedStream {
 public:
  explicit SocketGuardedStream(int sock) : sock_(sock) {}

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    address(true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    address(false, ip, port);
  }
  socket_t socket() const override { return sock_; }

 protected:
  ssize_t transport_read(char* p, std::size_t n, Clock::time_point deadline) override {
    for (;;) {
      pollfd fd{sock_, POLLIN, 0};
      const int ready = ::poll(&fd, 1, millis_until(deadline, GuardedHttpServer::kReadSeconds));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) return -1;  // the read timeout or the request's deadline
      const ssize_t got = ::recv(sock_, p, n, 0);
      if (got < 0 && errno == EINTR) continue;
      return got;
    }
  }
  bool transport_write(const char* p, std::size_t n, Clock::time_point deadline) override {
    while (n > 0) {
      pollfd fd{sock_, POLLOUT, 0};
      const int ready = ::poll(&fd, 1, millis_until(deadline, GuardedHttpServer::kWriteSeconds));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) return false;
      const ssize_t sent = ::send(sock_, p, n, MSG_NOSIGNAL);
      if (sent < 0 && errno == EINTR) continue;
      if (sent <= 0) return false;
      p += sent;
      n -= static_cast<std::size_t>(sent);
    }
    return true;
  }
  bool transport_wait_readable(double seconds) override {
    pollfd fd{sock_, POLLIN, 0};
    int ready;
    while ((ready = ::poll(&fd, 1, static_cast<int>(seconds * 1e3))) < 0 && errno == EINTR) {
    }
    return ready > 0;
  }

 private:
  void address(bool remote, std::string& ip, int& port) const {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    ip.clear();
    port = 0;
    auto* sa = reinterpret_cast<sockaddr*>(&a);
    if ((remote ? ::getpeername(sock_, sa, &len) : ::getsockname(sock_, sa, &len)) != 0) return;
    char text[INET6_ADDRSTRLEN] = {};
    if (a.ss_family == AF_INET) {
      const auto* in = reinterpret_cast<const sockaddr_in*>(&a);
      ::inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
      port = ntohs(in->sin_port);
    } else if (a.ss_family == AF_INET6) {
      const auto* in = reinterpret_cast<const sockaddr_in6*>(&a);
      ::inet_ntop(AF_INET6, &in->sin6_addr, text, sizeof text);
      port = ntohs(in->sin6_port);
    }
    ip = text;
  }
  int sock_;
};

// Bytes in memory: what answer() reads and writes.
class MemoryGuardedStream : public GuardedHttpServer::GuardedStream {
 public:
  explicit MemoryGuardedStream(std::string_view in) : in_(in) {}
  std::string out;

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 0;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = "127.0.0.1";
    port = 0;
  }
  socket_t socket() const override { return INVALID_SOCKET; }

 protected:
  ssize_t transport_read(char* p, std::size_t n, Clock::time_point) override {
    const std::size_t k = std::min(n, in_.size() - at_);
    std::memcpy(p, in_.data() + at_, k);
    at_ += k;
    return k == 0 ? -1 : static_cast<ssize_t>(k);
  }
  bool transport_write(const char* p, std::size_t n, Clock::time_point) override {
    out.append(p, n);
    return true;
  }
  bool transport_wait_readable(double) override { return at_ < in_.size(); }

 private:
  std::string_view in_;
  std::size_t at_ = 0;
};

// A request with a body (this server takes none) or a malformed Content-Length.
const char* body_problem(const httplib::Request& req) {
  if (req.has_header("Transfer-Encoding"))
    return "Transfer-Encoding: this server takes no request body\n";
  if (req.get_header_value_count("Content-Length") > 1) return "more than one Content-Length\n";
  if (!req.has_header("Content-Length")) return nullptr;
  const std::string v = req.get_header_value("Content-Length");
  if (v.empty() || !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return "Content-Length is not a number\n";
  if (v.find_first_not_of('0') != std::string::npos) return "this server takes no request body\n";
  return nullptr;
}

}  // namespace

GuardedHttpServer::GuardedHttpServer() {
  // cpp-httplib's default also sets SO_REUSEPORT, with which a second server on a taken
  // port would share it silently; SO_REUSEADDR alone lets a restart reuse the port.
  set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  new_task_queue = [] { return new httplib::ThreadPool(kThreads); };
  set_keep_alive_max_count(kRequestsPerConnection);
  set_keep_alive_timeout(static_cast<time_t>(kIdleSeconds));
  set_read_timeout(static_cast<time_t>(kReadSeconds));
  set_write_timeout(static_cast<time_t>(kWriteSeconds));
  set_payload_max_length(0);
  set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (const char* why = body_problem(req)) {
      res.status = 400;
      res.set_header("Connection", "close");
      res.set_content(why, "text/plain");
      if (t_stream) t_stream->close_after_this();
      return HandlerResponse::Handled;
    }
    return HandlerResponse::Unhandled;
  });
}

std::string GuardedHttpServer::listen_error(const std::string& host, int port) {
  return "--host " + host + " --port " + std::to_string(port) +
         ": cannot listen there (in use, or not an address of this machine)";
}

int GuardedHttpServer::bind_and_listen_or_say(const std::string& host, int port) {
  const int bound = bind_and_listen(host, port);
  if (bound <= 0) std::fprintf(stderr, "error: %s\n", listen_error(host, port).c_str());
  return bound;
}

int GuardedHttpServer::bind_and_listen(const std::string& host, int port) {
  const int bound = port == 0 ? bind_to_any_port(host) : (bind_to_port(host, port) ? port : -1);
  if (bound <= 0) return -1;
  if (::listen(svr_sock_, kBacklog) != 0) return -1;  // (again: a wider backlog)
  return bound;
}

void GuardedHttpServer::serve_connection(GuardedStream& stream) {
  const bool over_socket = stream.socket() != INVALID_SOCKET;
  for (int k = 0; k < kRequestsPerConnection; ++k) {
    if (!stream.wait_readable(kIdleSeconds)) break;         // idle: closed
    if (over_socket && svr_sock_ == INVALID_SOCKET) break;  // the server stops
    stream.start_request();
    bool closed = false;
    t_stream = &stream;
    const bool ok = process_request(stream, k + 1 == kRequestsPerConnection, closed, nullptr);
    t_stream = nullptr;
    if (!ok || closed || stream.refused() || stream.close_after()) break;
  }
}

bool GuardedHttpServer::process_and_close_socket(socket_t sock) {
  struct Slot {
    std::atomic<int>& n;
    int mine;
    explicit Slot(std::atomic<int>& c) : n(c), mine(++c) {}
    ~Slot() { --n; }
  } slot(active_);
  SocketGuardedStream stream(sock);
  if (slot.mine > kMaxConnections) {
    stream.start_request();
    stream.refuse(
        canned(503, "Service Unavailable",
               "more than " + std::to_string(kMaxConnections) + " connections at once; try again\n",
               "Retry-After: 1\r\n"));
  } else {
    serve_connection(stream);
  }
  ::shutdown(sock, SHUT_RDWR);
  ::close(sock);
  return true;
}

std::string GuardedHttpServer::answer(std::string_view request) {
  MemoryGuardedStream stream(request);
  serve_connection(stream);
  return std::move(stream.out);
}

}  // namespace magchain
