// The page of `magchain live`: plain HTML and JavaScript, served by the program (no build
// step, nothing fetched from elsewhere). It shows the newest frame (long-polled JPEGs,
// scaled to the window), maps pointer, wheel and key events back to frame pixels exactly
// (pointer capture while a button is down, so a slider drag follows the pointer off the
// image) and sends them in batches, one request in flight at a time; a viewer is told so.
#pragma once
#include <string>

namespace magchain {

std::string live_page(const std::string& title);

}  // namespace magchain
