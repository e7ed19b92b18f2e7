// The sph model's check of a resolved run: the beads' speed against the speed of sound
// (weak compressibility, paper Sec. III).
#pragma once
#include "engine/params.hpp"

namespace magchain {

struct RunSetup;

// Throws ParamException("fluid.sound_speed") when the beads would move above Mach 0.1;
// nothing for a run without beads.
void check_mach_of_beads(const Params& p, const RunSetup& s);

}  // namespace magchain
