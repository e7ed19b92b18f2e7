// `magchain serve`: the live view over HTTP, through a real child process and an HTTP
// client. Its newest frame is the picture `play --out` renders of that frame (the same
// renderer, history and look); it follows a stream that grows; Ctrl-C ends it (exit 0);
// a port that is taken is refused naming it; hostile clients (idle, slow, malformed, too
// many) do not keep it from answering.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "app/serve/guarded_http_server.hpp"
#include "app/serve/live_view_routes.hpp"
#include "render/image.hpp"
#include "tests/support/files.hpp"
#include "tests/support/program.hpp"
#include "tests/support/served_program.hpp"

namespace fs = std::filesystem;

namespace {

using magchain::test::slurp;

const auto run_shell = magchain::test::shell_exit_code;

class Serve : public magchain::test::ServedProgram {
 protected:
  Serve() : ServedProgram("serve") {}
  // The standard output of `magchain ARGS`.
  std::string output_of(const std::string& args) {
    run_shell("cd '" + dir_.string() + "' && '" MAGCHAIN_BIN "' " + args + " >out.txt 2>/dev/null");
    return slurp(dir_ / "out.txt");
  }
  // The number of frames of a stream, from its index.
  std::int64_t frames_of(const std::string& stream) {
    return static_cast<std::int64_t>(
        nlohmann::json::parse(output_of("play " + stream + " --info --json"))["frames"].size());
  }
  // status.json once its frame is `frame` (or the last answer after 20 s).
  nlohmann::json status_at(httplib::Client& c, std::int64_t frame) {
    nlohmann::json s;
    for (int i = 0; i < 200; ++i) {
      if (auto res = c.Get("/status.json"); res && res->status == 200) {
        s = nlohmann::json::parse(res->body);
        if (s["frame"].get<std::int64_t>() == frame) return s;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return s;
  }
};

}  // namespace

TEST_F(Serve, TheNewestFrameIsWhatPlayRendersOfIt) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1"), 0)
      << slurp(dir_ / "err.txt");
  const std::string look = " --size 320x240 --view fig4";
  const int port = start("run/run.mcs" + look);
  ASSERT_GT(port, 0) << slurp(dir_ / "serve.err");
  httplib::Client c("127.0.0.1", port);
  const std::int64_t last = frames_of("run/run.mcs") - 1;
  const nlohmann::json s = status_at(c, last);
  ASSERT_EQ(s["frame"], last) << s.dump();
  EXPECT_EQ(s["indexed"], true);
  EXPECT_EQ(s["frames"], last + 1);
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("status.json"), std::string::npos);
  auto png = c.Get("/frame.png");
  ASSERT_TRUE(png);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  std::ofstream(dir_ / "served.png", std::ios::binary) << png->body;
  ASSERT_EQ(magchain("play run/run.mcs --out played --frame " + std::to_string(last) + look), 0);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(last));
  const magchain::Image served = magchain::read_png((dir_ / "served.png").string());
  const magchain::Image played = magchain::read_png((dir_ / "played" / name).string());
  EXPECT_EQ(served.width, 320);
  EXPECT_EQ(served.height, 240);
  EXPECT_TRUE(served.rgba == played.rgba) << "the served frame differs from play's";
  EXPECT_EQ(stop(), 0);
  EXPECT_NE(slurp(dir_ / "serve.out").find("serve: stopped"), std::string::npos)
      << slurp(dir_ / "serve.out");
}

// A stream that grows (here: a cut-off stream completed underneath the server, as a run
// writes it) is followed to its newest frame.
TEST_F(Serve, AGrowingStreamIsFollowed) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.1"), 0);
  const std::string whole = slurp(dir_ / "run" / "run.mcs");
  fs::create_directories(dir_ / "live");
  std::ofstream(dir_ / "live" / "run.mcs", std::ios::binary) << whole.substr(0, whole.size() / 3);
  const int port = start("live/run.mcs --size 160x120");
  ASSERT_GT(port, 0) << slurp(dir_ / "serve.err");
  httplib::Client c("127.0.0.1", port);
  nlohmann::json early;
  for (int i = 0; i < 200 && !(early.contains("frame") && early["frame"].get<int>() >= 0); ++i) {
    if (auto res = c.Get("/status.json"); res) early = nlohmann::json::parse(res->body);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_GE(early["frame"].get<int>(), 0) << early.dump();
  EXPECT_EQ(early["indexed"], false);
  std::ofstream(dir_ / "live" / "run.mcs", std::ios::binary | std::ios::app)
      << whole.substr(whole.size() / 3);
  const std::int64_t frames = frames_of("run/run.mcs");
  const nlohmann::json s = status_at(c, frames - 1);
  EXPECT_EQ(s["frame"], frames - 1) << s.dump();
  EXPECT_GT(frames - 1, early["frame"].get<std::int64_t>());
  EXPECT_EQ(stop(), 0);
}

TEST_F(Serve, ATakenPortOrAMissingStreamIsRefused) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.05"), 0);
  const int port = start("run/run.mcs --size 160x120");
  ASSERT_GT(port, 0);
  expect_the_taken_port_refused(port, "run/run.mcs");
  EXPECT_EQ(magchain("serve nothere/run.mcs --timeout 0.3"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("nothere/run.mcs: cannot open"), std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_EQ(magchain("serve run/run.mcs --set fluid.dx=1"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("only render.* keys"), std::string::npos)
      << slurp(dir_ / "err.txt");
  EXPECT_EQ(stop(), 0);
}

// ---------------------------------------------------------------------------------------------
// Hostile clients (app/serve/guarded_http_server.hpp). First without a socket: the bytes
// the server answers to raw requests; then against a server started here, with idle and
// slow clients holding connections while /status.json is asked.
// ---------------------------------------------------------------------------------------------

namespace {

// The server with the real routes and a status, answering `request`.
std::string answer(const std::string& request) {
  magchain::GuardedHttpServer server;
  magchain::Newest newest;
  newest.status = {{"frame", 3}};
  newest.png = "png";
  magchain::add_live_view_routes(server, newest, magchain::live_view_page("s.mcs"));
  return server.answer(request);
}

std::string status_line(const std::string& reply) { return reply.substr(0, reply.find("\r\n")); }

}  // namespace

TEST(ServeRequests, GetAndHeadAreServedAndPipelinedRequestsAnswered) {
  const std::string one = answer("GET /status.json HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(status_line(one), "HTTP/1.1 200 OK") << one;
  EXPECT_NE(one.find("{\"frame\":3}"), std::string::npos) << one;
  const std::string two = answer(
      "GET /status.json HTTP/1.1\r\nHost: x\r\n\r\nHEAD /frame.png HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(two.find("HTTP/1.1 200 OK"), 0u) << two;
  EXPECT_NE(two.find("HTTP/1.1 200 OK", 10), std::string::npos) << two;
  EXPECT_EQ(status_line(answer("GET /nothing HTTP/1.1\r\n\r\n")), "HTTP/1.1 404 Not Found");
}

TEST(ServeRequests, OtherMethodsAre405BeforeAnyBodyIsRead) {
  for (const char* method : {"POST", "PUT", "PATCH", "DELETE", "OPTIONS", "TRACE", "BREW"}) {
    // (no body follows the Content-Length: the answer must not wait for it)
    const std::string reply = answer(
        std::string(method) + " /status.json HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n");
    EXPECT_EQ(status_line(reply), "HTTP/1.1 405 Method Not Allowed") << method << ": " << reply;
    EXPECT_NE(reply.find("Allow: GET, HEAD\r\n"), std::string::npos) << reply;
    EXPECT_NE(reply.find("Connection: close\r\n"), std::string::npos) << reply;
  }
}

TEST(ServeRequests, MalformedRequestsAre400) {
  const std::string tls_hello("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11);
  const std::vector<std::string> bad = {
      std::string("GET /\0 HTTP/1.1\r\n\r\n", 20),           // a NUL in the request line
      std::string("GET / HTTP/1.1\r\nX: a\0b\r\n\r\n", 25),  // a NUL in a header
      tls_hello,                                             // a TLS client hello
      "hello\r\n\r\n",                                       // no request line
      "GET / HTTP/1.1\r\nContent-Length: abc\r\n\r\n",       // a bad Content-Length
      "GET / HTTP/1.1\r\nContent-Length: -1\r\n\r\n",
      "GET / HTTP/1.1\r\nContent-Length: 5\r\n\r\nhello",  // a body on GET
      "GET / HTTP/1.1\r\nContent-Length: 0\r\nContent-Length: 0\r\n\r\n",
      "GET / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n",
  };
  for (const std::string& request : bad) {
    const std::string reply = answer(request);
    EXPECT_EQ(status_line(reply), "HTTP/1.1 400 Bad Request")
        << nlohmann::json(request).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
        << ": " << reply;
    EXPECT_NE(reply.find("Connection: close\r\n"), std::string::npos) << reply;
  }
  EXPECT_EQ(status_line(answer("GET / HTTP/1.1\r\nX: " + std::string(20000, 'a') + "\r\n\r\n")),
            "HTTP/1.1 431 Request Header Fields Too Large");
  EXPECT_EQ(status_line(answer("GET /status.json HTTP/1.1\r\nContent-Length: 0\r\n\r\n")),
            "HTTP/1.1 200 OK");
}

namespace {

// A TCP connection to 127.0.0.1:port (-1: none).
int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// What the server answers to `bytes` sent on a fresh connection within `seconds` ("" none).
std::string raw_reply(int port, const std::string& bytes, double seconds) {
  const int fd = connect_to(port);
  if (fd < 0) return "";
  ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  std::string got;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        end - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    char buf[4096];
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return got;
}

// Holds `idle` connections that send nothing and `slow` ones that send a request's head
// a byte every 200 ms, each opened again when the server closes it, until stopped.
class Attackers {
 public:
  Attackers(int port, int idle, int slow)
      : port_(port), fds_(static_cast<std::size_t>(idle + slow), -1), idle_(idle) {
    thread_ = std::thread([this] { loop(); });
  }
  ~Attackers() {
    stop_ = true;
    thread_.join();
    for (int fd : fds_)
      if (fd >= 0) ::close(fd);
  }
  int reopened() const { return reopened_; }

 private:
  void loop() {
    const std::string head = "GET /status.json HTTP/1.1\r\nHost: x\r\nX-Slow: ";
    std::vector<std::size_t> sent(fds_.size(), 0);
    while (!stop_) {
      for (std::size_t i = 0; i < fds_.size() && !stop_; ++i) {
        if (fds_[i] >= 0) {
          // closed by the server?
          pollfd p{fds_[i], POLLIN, 0};
          char c;
          if (::poll(&p, 1, 0) > 0 && ::recv(fds_[i], &c, 1, MSG_DONTWAIT) <= 0) {
            ::close(fds_[i]);
            fds_[i] = -1;
            ++reopened_;
          }
        }
        if (fds_[i] < 0) {
          fds_[i] = connect_to(port_);
          sent[i] = 0;
          continue;
        }
        if (static_cast<int>(i) >= idle_) {  // slow: one more byte
          const char c = sent[i] < head.size() ? head[sent[i]] : 'a';
          if (::send(fds_[i], &c, 1, MSG_NOSIGNAL) == 1) ++sent[i];
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  int port_;
  std::vector<int> fds_;
  int idle_;
  std::atomic<bool> stop_{false};
  std::atomic<int> reopened_{0};
  std::thread thread_;
};

}  // namespace

// 20 idle and 30 slow clients hold connections (reopened as the server drops them) while
// /status.json is asked ten times: each is answered within 5 s (the attackers would hold
// it for ever). Unsupported methods and bytes that are no HTTP are answered within 3 s
// meanwhile. (Before the guarded loop, the
// 8 threads of cpp-httplib's pool were held and status.json timed out.)
TEST_F(Serve, StatusKeepsAnsweringWhileIdleAndSlowClientsHoldConnections) {
  ASSERT_EQ(magchain("run quick --out run -q --no-frames --set time.rotations=0.05"), 0);
  const int port = start("run/run.mcs --size 160x120");
  ASSERT_GT(port, 0) << slurp(dir_ / "serve.err");
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(5);
  c.set_read_timeout(5);
  ASSERT_TRUE(c.Get("/status.json"));
  {
    Attackers attackers(port, 20, 30);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // all 50 connected
    int answered = 0;
    for (int i = 0; i < 10; ++i) {
      auto res = c.Get("/status.json");
      if (res && res->status == 200) ++answered;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    EXPECT_EQ(answered, 10);
    EXPECT_EQ(status_line(raw_reply(port, "POST /status.json HTTP/1.1\r\nHost: x\r\n\r\n", 3.0)),
              "HTTP/1.1 405 Method Not Allowed");
    EXPECT_EQ(status_line(raw_reply(
                  port, std::string("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03", 11), 3.0)),
              "HTTP/1.1 400 Bad Request");
    EXPECT_EQ(status_line(raw_reply(port, std::string("GET /\0\r\n\r\n", 10), 3.0)),
              "HTTP/1.1 400 Bad Request");
    // The idle ones are dropped after the idle timeout and the slow ones at their
    // request's deadline: the attackers had to reopen connections.
    EXPECT_GT(attackers.reopened(), 20);
  }
  EXPECT_EQ(stop(), 0);
}

// Beyond the connection limit, a connection is answered 503 at once. The server runs in
// this process so the test can see its own count of connections rather than guess how
// long taking them up takes on a loaded machine. The held ones send half a request's
// head; the server drops each after its read timeout, so they are opened again as it
// does. One connection more is tried when the server has held exactly kMaxConnections
// for 50 ms, and its answer counts only if none of the held ones was dropped meanwhile
// (at most 60 s of tries).
TEST(ServeLimits, ConnectionsBeyondTheLimitAreAnswered503) {
  magchain::GuardedHttpServer server;
  server.Get("/status.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{}", "application/json");
  });
  const int port = server.bind_and_listen("127.0.0.1", 0);
  ASSERT_GT(port, 0);
  std::thread loop([&] { server.listen_after_bind(); });
  const std::string half = "GET /status.json HTTP/1.1\r\nHost: x\r\n";
  std::vector<int> held(magchain::GuardedHttpServer::kMaxConnections, -1);
  const auto all_held = [&] {
    for (int fd : held) {
      pollfd p{fd, POLLIN, 0};
      if (fd < 0 || ::poll(&p, 1, 0) != 0) return false;  // closed (or answered)
    }
    return true;
  };
  const auto full = [&] {
    return server.active_connections() == magchain::GuardedHttpServer::kMaxConnections;
  };
  std::string over;
  bool clean = false;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!clean && std::chrono::steady_clock::now() < end) {
    for (int& fd : held) {  // (re)open the ones the server closed
      pollfd p{fd, POLLIN, 0};
      if (fd >= 0 && ::poll(&p, 1, 0) == 0) continue;
      if (fd >= 0) ::close(fd);
      fd = connect_to(port);
      if (fd >= 0) ::send(fd, half.data(), half.size(), MSG_NOSIGNAL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!full() || !all_held()) continue;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (!full() || !all_held()) continue;
    over = raw_reply(port, "GET /status.json HTTP/1.1\r\nHost: x\r\n\r\n", 1.0);
    clean = all_held();
  }
  for (int fd : held)
    if (fd >= 0) ::close(fd);
  server.stop();
  loop.join();
  ASSERT_TRUE(clean) << "the server never held " << magchain::GuardedHttpServer::kMaxConnections
                     << " connections long enough to try one more";
  EXPECT_EQ(status_line(over), "HTTP/1.1 503 Service Unavailable") << over;
  EXPECT_NE(over.find("Retry-After: 1"), std::string::npos) << over;
}
