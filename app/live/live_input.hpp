// The browser's input events of `magchain live`, checked before they reach Dear ImGui, and
// the rule of who may send them. Pure: no sockets, no ImGui (tests/unit/test_live_input.cpp).
//
// A batch is a JSON array of events in frame pixels (the page maps its scaled image back):
//   {"t":"move","x":X,"y":Y}             pointer position
//   {"t":"down","b":B,"x":X,"y":Y}       button B (0 left, 1 right, 2 middle) pressed
//   {"t":"up","b":B,"x":X,"y":Y}         released
//   {"t":"wheel","dx":DX,"dy":DY}        wheel, in lines (|d| <= 10)
//   {"t":"key","k":NAME,"down":BOOL}     a named key (kLiveKeys)
//   {"t":"char","c":CODE}                a typed character (printable, < 0x110000)
// An event that is not one of these, with coordinates outside the frame, an unknown key or
// extra members, is dropped and counted; so is a batch that is no JSON array, and the part
// of a batch beyond kMaxBatch events. The queue holds at most kQueueCapacity events; events
// that find it full are dropped and counted (a flood never grows memory or blocks).
#pragma once
#include <array>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace magchain {

struct LiveEvent {
  enum class Type { Move, Down, Up, Wheel, Key, Char };
  Type type = Type::Move;
  float x = 0, y = 0;      // Move, Down, Up: frame pixels
  int button = 0;          // Down, Up
  float dx = 0, dy = 0;    // Wheel
  int key = 0;             // Key: index into kLiveKeys
  bool down = false;       // Key
  unsigned codepoint = 0;  // Char
};

// The keys a page may send (KeyboardEvent.key names); the index is the event's key.
constexpr std::array<const char*, 13> kLiveKeys = {
    "Tab",    "ArrowLeft", "ArrowRight", "ArrowUp", "ArrowDown", "Home", "End",
    "Delete", "Backspace", "Enter",      "Escape",  " ",         "Shift"};

// Why events were dropped, counted.
struct InputCounts {
  std::int64_t accepted = 0;
  std::int64_t malformed = 0;     // no JSON array, or an event of the wrong shape
  std::int64_t out_of_frame = 0;  // coordinates outside 0 <= x < width, 0 <= y < height
  std::int64_t unknown_key = 0;
  std::int64_t flood = 0;    // beyond kMaxBatch, or the queue was full
  std::int64_t refused = 0;  // sent by a client that does not control (LiveSeat)
  std::int64_t dropped() const { return malformed + out_of_frame + unknown_key + flood + refused; }
};

constexpr std::size_t kMaxBatch = 64;
constexpr std::size_t kQueueCapacity = 256;

// The valid events of a batch, in order; counts what was dropped and why.
std::vector<LiveEvent> parse_live_events(std::string_view batch, int width, int height,
                                         InputCounts& counts);

// The events waiting for the next frame: bounded, thread-safe.
class LiveInputQueue {
 public:
  // Checks the batch against the frame's size and queues its valid events.
  void push_batch(std::string_view batch, int width, int height);
  void count_refused(std::int64_t n = 1);
  // Everything queued, in order (the render thread, before a frame).
  std::vector<LiveEvent> take();
  InputCounts counts() const;

 private:
  mutable std::mutex m_;
  std::deque<LiveEvent> q_;
  InputCounts counts_;
};

// One controller at a time. The first client to ask gets the control token; a client is
// a viewer while the controller is seen (a request carrying its token) within
// `hold_seconds`; after that the seat is free for the next to ask. Thread-safe.
class LiveSeat {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LiveSeat(double hold_seconds = 5.0, std::uint64_t seed = 0);
  struct Claim {
    bool control = false;
    std::string token;  // control: the token to send with every event batch
    int client = 0;     // this client's number (1, 2, ...)
  };
  Claim claim(Clock::time_point now = Clock::now());
  // Whether token is the controller's (and it is seen now).
  bool controls(const std::string& token, Clock::time_point now = Clock::now());
  // A page that closes hands the seat back at once.
  void release(const std::string& token);
  int clients() const;

 private:
  bool held(Clock::time_point now) const;
  mutable std::mutex m_;
  double hold_;
  std::uint64_t state_;
  std::string token_;
  Clock::time_point seen_{};
  int clients_ = 0;
};

}  // namespace magchain
