// What `magchain live` answers over HTTP (GET only: the guarded server refuses bodies,
// so an input batch travels in the query string, which its head limit bounds):
//   /             the page (app/live/live_page)
//   /hello        a client's number and, for the first (while it is seen), the control token;
//                 the frame's size and whether the page takes lossless frames
//   /bye?token=   the controller hands the seat back
//   /frame.jpg?after=N[&token=]  the newest frame once it is newer than N (waits up to 1 s,
//                 else 204); X-Frame names it
//   /frame.png[?after=N]  the newest frame, lossless (PNG); with `after`, once it is newer
//                 than N, as /frame.jpg waits (the page's frames with --lossless)
//   /ui.json      the panel's widgets (label, rectangle in frame pixels), the engine's
//                 state, the input counters and the clients
//   /input?token=T&e=BATCH   input events (app/live/live_input.hpp); a client that does
//                 not hold the token gets 403 and its events are counted as refused
#pragma once
#include <httplib.h>

#include "app/live/live_frames.hpp"
#include "app/live/live_input.hpp"

namespace magchain {

class Doorbell;

struct LiveEndpoints {
  LiveFrames& frames;
  LiveInputQueue& input;
  LiveSeat& seat;
  Doorbell& bell;
  int width = 0, height = 0;
  std::string page;
  bool lossless = false;  // the page takes /frame.png (--lossless)
};

void add_live_routes(httplib::Server& server, LiveEndpoints& endpoints);

}  // namespace magchain
