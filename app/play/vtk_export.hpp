// VTK XML export of stream frames for other tools (ParaView, VisIt, pyvista): one
// PolyData file (.vtp) per frame with every point of the frame (beads, the particles
// of the sph beads, the stored fluid particles) and a .pvd collection that gives
// each file its time. Arrays are inline base64 binary (header UInt64), Float64.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "engine/io/stream_record.hpp"

namespace magchain {

// Point kinds of the `kind` array.
constexpr int kVtkFluid = 0, kVtkBead = 1, kVtkBeadParticle = 2;

// Writes the frame to path (throws std::runtime_error naming the path). Point data:
// kind, id (bead number, or fluid particle number), radius (bead radius; dx/2 for
// particles), velocity, angular_velocity, orientation (quaternion w, x, y, z).
void write_vtp(const std::string& path, const stream::StreamHeader& header, const stream::StreamFrame& frame);

// files: (t, file name relative to the .pvd).
void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& files);

std::string base64_encode(const std::uint8_t* p, std::size_t n);

}  // namespace magchain
