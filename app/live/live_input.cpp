#include "app/live/live_input.hpp"

#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

namespace magchain {

namespace {

using json = nlohmann::json;

bool number(const json& e, const char* key, float& out) {
  const auto it = e.find(key);
  if (it == e.end() || !it->is_number()) return false;
  const double v = it->get<double>();
  if (!std::isfinite(v)) return false;
  out = static_cast<float>(v);
  return true;
}

// Whether e has exactly these members.
bool members(const json& e, std::initializer_list<const char*> keys) {
  if (e.size() != keys.size()) return false;
  for (const char* k : keys)
    if (!e.contains(k)) return false;
  return true;
}

enum class Verdict { Ok, Malformed, OutOfFrame, UnknownKey };

Verdict pointer(const json& e, LiveEvent& ev, int width, int height, bool with_button) {
  if (with_button ? !members(e, {"t", "b", "x", "y"}) : !members(e, {"t", "x", "y"}))
    return Verdict::Malformed;
  if (!number(e, "x", ev.x) || !number(e, "y", ev.y)) return Verdict::Malformed;
  if (with_button) {
    const auto& b = e["b"];
    if (!b.is_number_integer() || b.get<std::int64_t>() < 0 || b.get<std::int64_t>() > 2)
      return Verdict::Malformed;
    ev.button = static_cast<int>(b.get<std::int64_t>());
  }
  if (!(ev.x >= 0 && ev.y >= 0 && ev.x < static_cast<float>(width) &&
        ev.y < static_cast<float>(height)))
    return Verdict::OutOfFrame;
  return Verdict::Ok;
}

Verdict one_event(const json& e, LiveEvent& ev, int width, int height) {
  using T = LiveEvent::Type;
  if (!e.is_object()) return Verdict::Malformed;
  const auto t = e.find("t");
  if (t == e.end() || !t->is_string()) return Verdict::Malformed;
  const std::string& type = t->get_ref<const std::string&>();
  if (type == "move") {
    ev.type = T::Move;
    return pointer(e, ev, width, height, false);
  }
  if (type == "down" || type == "up") {
    ev.type = type == "down" ? T::Down : T::Up;
    return pointer(e, ev, width, height, true);
  }
  if (type == "wheel") {
    ev.type = T::Wheel;
    if (!members(e, {"t", "dx", "dy"}) || !number(e, "dx", ev.dx) || !number(e, "dy", ev.dy) ||
        std::abs(ev.dx) > 10 || std::abs(ev.dy) > 10)
      return Verdict::Malformed;
    return Verdict::Ok;
  }
  if (type == "key") {
    ev.type = T::Key;
    if (!members(e, {"t", "k", "down"}) || !e["k"].is_string() || !e["down"].is_boolean())
      return Verdict::Malformed;
    const std::string& k = e["k"].get_ref<const std::string&>();
    for (std::size_t i = 0; i < kLiveKeys.size(); ++i)
      if (k == kLiveKeys[i]) {
        ev.key = static_cast<int>(i);
        ev.down = e["down"].get<bool>();
        return Verdict::Ok;
      }
    return Verdict::UnknownKey;
  }
  if (type == "char") {
    ev.type = T::Char;
    if (!members(e, {"t", "c"}) || !e["c"].is_number_integer()) return Verdict::Malformed;
    const std::int64_t c = e["c"].get<std::int64_t>();
    if (c < 0x20 || c == 0x7f || c >= 0x110000 || (c >= 0xd800 && c < 0xe000))
      return Verdict::Malformed;
    ev.codepoint = static_cast<unsigned>(c);
    return Verdict::Ok;
  }
  return Verdict::Malformed;
}

}  // namespace

std::vector<LiveEvent> parse_live_events(std::string_view batch, int width, int height,
                                         InputCounts& counts) {
  std::vector<LiveEvent> out;
  const json j = json::parse(batch.begin(), batch.end(), nullptr, false);
  if (j.is_discarded() || !j.is_array()) {
    ++counts.malformed;
    return out;
  }
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (i >= kMaxBatch) {
      counts.flood += static_cast<std::int64_t>(j.size() - kMaxBatch);
      break;
    }
    LiveEvent ev;
    switch (one_event(j[i], ev, width, height)) {
      case Verdict::Ok:
        out.push_back(ev);
        break;
      case Verdict::Malformed:
        ++counts.malformed;
        break;
      case Verdict::OutOfFrame:
        ++counts.out_of_frame;
        break;
      case Verdict::UnknownKey:
        ++counts.unknown_key;
        break;
    }
  }
  return out;
}

void LiveInputQueue::push_batch(std::string_view batch, int width, int height) {
  InputCounts c;
  std::vector<LiveEvent> events = parse_live_events(batch, width, height, c);
  std::lock_guard<std::mutex> lock(m_);
  counts_.malformed += c.malformed;
  counts_.out_of_frame += c.out_of_frame;
  counts_.unknown_key += c.unknown_key;
  counts_.flood += c.flood;
  for (const LiveEvent& e : events) {
    if (q_.size() >= kQueueCapacity) {
      ++counts_.flood;
      continue;
    }
    q_.push_back(e);
    ++counts_.accepted;
  }
}

void LiveInputQueue::count_refused(std::int64_t n) {
  std::lock_guard<std::mutex> lock(m_);
  counts_.refused += n;
}

std::vector<LiveEvent> LiveInputQueue::take() {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<LiveEvent> out(q_.begin(), q_.end());
  q_.clear();
  return out;
}

InputCounts LiveInputQueue::counts() const {
  std::lock_guard<std::mutex> lock(m_);
  return counts_;
}

LiveSeat::LiveSeat(double hold_seconds, std::uint64_t seed) : hold_(hold_seconds) {
  if (seed == 0) {
    std::random_device rd;
    seed = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }
  state_ = seed;
}

bool LiveSeat::held(Clock::time_point now) const {
  return !token_.empty() && std::chrono::duration<double>(now - seen_).count() <= hold_;
}

LiveSeat::Claim LiveSeat::claim(Clock::time_point now) {
  std::lock_guard<std::mutex> lock(m_);
  Claim c;
  c.client = ++clients_;
  if (held(now)) return c;
  // splitmix64: a token nobody else guesses by counting.
  state_ += 0x9e3779b97f4a7c15ULL;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  token_ = fmt::format("{:016x}{:04x}", z, static_cast<unsigned>(c.client) & 0xffffu);
  seen_ = now;
  c.control = true;
  c.token = token_;
  return c;
}

bool LiveSeat::controls(const std::string& token, Clock::time_point now) {
  std::lock_guard<std::mutex> lock(m_);
  if (token.empty() || token != token_ || !held(now)) return false;
  seen_ = now;
  return true;
}

void LiveSeat::release(const std::string& token) {
  std::lock_guard<std::mutex> lock(m_);
  if (!token.empty() && token == token_) token_.clear();
}

int LiveSeat::clients() const {
  std::lock_guard<std::mutex> lock(m_);
  return clients_;
}

}  // namespace magchain
