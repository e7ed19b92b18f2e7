// The browser's input events of `magchain live` (app/live/live_input): what is accepted,
// what is dropped and how it is counted, the bounded queue, and the one-controller rule.
#include <gtest/gtest.h>

#include <string>

#include "app/live/live_input.hpp"

namespace magchain {
namespace {

using T = LiveEvent::Type;

TEST(LiveInput, AcceptsEachEventTypeInOrderWithItsValues) {
  InputCounts c;
  const auto ev = parse_live_events(
      R"([{"t":"move","x":10.5,"y":20},{"t":"down","b":0,"x":1,"y":2},{"t":"up","b":2,"x":639,"y":359},
          {"t":"wheel","dx":0,"dy":-3},{"t":"key","k":"ArrowLeft","down":true},{"t":"char","c":65}])",
      640, 360, c);
  ASSERT_EQ(ev.size(), 6u);
  EXPECT_EQ(ev[0].type, T::Move);
  EXPECT_FLOAT_EQ(ev[0].x, 10.5f);
  EXPECT_FLOAT_EQ(ev[0].y, 20.0f);
  EXPECT_EQ(ev[1].type, T::Down);
  EXPECT_EQ(ev[1].button, 0);
  EXPECT_EQ(ev[2].type, T::Up);
  EXPECT_EQ(ev[2].button, 2);
  EXPECT_EQ(ev[3].type, T::Wheel);
  EXPECT_FLOAT_EQ(ev[3].dy, -3.0f);
  EXPECT_EQ(ev[4].type, T::Key);
  EXPECT_STREQ(kLiveKeys[static_cast<std::size_t>(ev[4].key)], "ArrowLeft");
  EXPECT_TRUE(ev[4].down);
  EXPECT_EQ(ev[5].type, T::Char);
  EXPECT_EQ(ev[5].codepoint, 65u);
  EXPECT_EQ(c.dropped(), 0);
}

TEST(LiveInput, MalformedBatchesAreOneMalformedCountEach) {
  for (const char* bad : {"", "[", "{\"t\":\"move\"}", "null", "[1,2", "\xff\xfe", "42"}) {
    InputCounts c;
    EXPECT_TRUE(parse_live_events(bad, 640, 360, c).empty()) << bad;
    EXPECT_EQ(c.malformed, 1) << bad;
  }
}

TEST(LiveInput, EventsOfTheWrongShapeAreDroppedAndTheRestKept) {
  InputCounts c;
  const auto ev = parse_live_events(
      R"([{"t":"move","x":"1","y":2}, {"t":"move","x":1}, {"t":"move","x":1,"y":2,"z":3},
          {"t":"down","b":7,"x":1,"y":2}, {"t":"down","b":0.5,"x":1,"y":2}, {"t":"jump"}, 5, [],
          {"t":"wheel","dx":0,"dy":11}, {"t":"key","k":"Tab","down":1}, {"t":"char","c":10},
          {"t":"char","c":55296}, {"t":"move","x":3,"y":4}])",
      640, 360, c);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_FLOAT_EQ(ev[0].x, 3.0f);
  EXPECT_EQ(c.malformed, 12);
  EXPECT_EQ(c.out_of_frame + c.unknown_key + c.flood, 0);
}

TEST(LiveInput, CoordinatesOutsideTheFrameAndUnknownKeysAreCountedApart) {
  InputCounts c;
  const auto ev = parse_live_events(
      R"([{"t":"move","x":640,"y":0}, {"t":"move","x":-0.01,"y":0}, {"t":"up","b":0,"x":0,"y":360},
          {"t":"move","x":639.99,"y":359.99}, {"t":"key","k":"F5","down":true},
          {"t":"key","k":"Meta","down":false}])",
      640, 360, c);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(c.out_of_frame, 3);
  EXPECT_EQ(c.unknown_key, 2);
  EXPECT_EQ(c.malformed, 0);
}

std::string moves(std::size_t n) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i)
    s += std::string(i ? "," : "") + R"({"t":"move","x":1,"y":1})";
  return s + "]";
}

TEST(LiveInput, ABatchBeyondItsLimitIsCutAndTheRestCountedAsFlood) {
  InputCounts c;
  EXPECT_EQ(parse_live_events(moves(kMaxBatch + 36), 640, 360, c).size(), kMaxBatch);
  EXPECT_EQ(c.flood, 36);
}

TEST(LiveInput, TheQueueHoldsAtMostItsCapacityAndCountsTheRest) {
  LiveInputQueue q;
  for (int i = 0; i < 5; ++i) q.push_batch(moves(kMaxBatch), 640, 360);  // 320 events
  const InputCounts c = q.counts();
  EXPECT_EQ(c.accepted, static_cast<std::int64_t>(kQueueCapacity));
  EXPECT_EQ(c.flood, static_cast<std::int64_t>(5 * kMaxBatch - kQueueCapacity));
  EXPECT_EQ(q.take().size(), kQueueCapacity);
  EXPECT_TRUE(q.take().empty());
  q.push_batch(moves(3), 640, 360);  // room again once taken
  EXPECT_EQ(q.take().size(), 3u);
  q.count_refused(2);
  EXPECT_EQ(q.counts().refused, 2);
}

TEST(LiveSeat, TheFirstClientControlsAndTheOthersView) {
  LiveSeat seat(5.0, 1234);
  const auto t0 = LiveSeat::Clock::now();
  const LiveSeat::Claim a = seat.claim(t0);
  const LiveSeat::Claim b = seat.claim(t0 + std::chrono::seconds(1));
  EXPECT_TRUE(a.control);
  EXPECT_FALSE(a.token.empty());
  EXPECT_FALSE(b.control);
  EXPECT_TRUE(b.token.empty());
  EXPECT_EQ(a.client, 1);
  EXPECT_EQ(b.client, 2);
  EXPECT_TRUE(seat.controls(a.token, t0 + std::chrono::seconds(2)));
  EXPECT_FALSE(seat.controls("", t0 + std::chrono::seconds(2)));
  EXPECT_FALSE(seat.controls(a.token + "0", t0 + std::chrono::seconds(2)));
  EXPECT_EQ(seat.clients(), 2);
}

TEST(LiveSeat, AControllerNotSeenForTheHoldTimeLosesTheSeatToTheNext) {
  LiveSeat seat(5.0, 99);
  const auto t0 = LiveSeat::Clock::now();
  const LiveSeat::Claim a = seat.claim(t0);
  EXPECT_TRUE(seat.controls(a.token, t0 + std::chrono::seconds(4)));  // seen: the hold restarts
  EXPECT_FALSE(seat.claim(t0 + std::chrono::seconds(8)).control);
  const LiveSeat::Claim c = seat.claim(t0 + std::chrono::seconds(10));
  EXPECT_TRUE(c.control);
  EXPECT_NE(c.token, a.token);
  EXPECT_FALSE(seat.controls(a.token, t0 + std::chrono::seconds(10)));
  EXPECT_TRUE(seat.controls(c.token, t0 + std::chrono::seconds(10)));
}

TEST(LiveSeat, ReleaseHandsTheSeatBackAtOnceButOnlyForItsToken) {
  LiveSeat seat(5.0, 7);
  const auto t0 = LiveSeat::Clock::now();
  const LiveSeat::Claim a = seat.claim(t0);
  seat.release("not-the-token");
  EXPECT_FALSE(seat.claim(t0).control);
  seat.release(a.token);
  EXPECT_TRUE(seat.claim(t0).control);
}

}  // namespace
}  // namespace magchain
