// The movie of a run's PNG frames (render.movie), made with ffmpeg at the run's end.
#pragma once
#include <cstdint>
#include <string>

namespace magchain {

// An executable of that name on PATH, or "".
std::string find_on_path(const std::string& name);

// DIR/movie.mp4 from the frames (H.264, yuv420p so every player takes it). Throws.
// The movie of frames/frame_000000.png on; ffmpeg stops at the first number missing, so a
// gap in the numbers is refused rather than cut the movie short without a word. Returns the
// number of frames in it.
std::int64_t encode_movie(const std::string& ffmpeg, const std::string& dir, double fps,
                          std::int64_t frames);

}  // namespace magchain
