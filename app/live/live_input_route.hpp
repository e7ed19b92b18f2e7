// The /input route of `magchain live` (app/live/live_routes.hpp): the answer to
// GET /input?token=T&e=BATCH, kept apart from the other routes so that the fuzz harness
// (tests/fuzz/fuzz_live_input.cpp) drives the same code without a session.
#pragma once
#include <httplib.h>

#include <string>

#include "app/live/live_input.hpp"

namespace magchain {

// A query parameter's value (URL-decoded by cpp-httplib), or "" when it is absent.
std::string live_param(const httplib::Request& q, const char* key);

// 403, the batch counted as refused, unless T is the controller's (LiveSeat::controls);
// else 200 and the batch's valid events queued (LiveInputQueue::push_batch checks them
// against the frame's width x height). Whether the batch was taken.
bool answer_live_input(LiveInputQueue& input, LiveSeat& seat, int width, int height,
                       const httplib::Request& q, httplib::Response& res);

}  // namespace magchain
