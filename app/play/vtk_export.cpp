#include "app/play/vtk_export.hpp"

#include <fmt/core.h>

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "engine/io/output_file.hpp"

namespace magchain {

std::string base64_encode(const std::uint8_t* p, std::size_t n) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve(4 * ((n + 2) / 3));
  std::size_t i = 0;
  for (; i + 2 < n; i += 3) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < n) {
    const std::uint32_t v = (p[i] << 16) | (i + 1 < n ? p[i + 1] << 8 : 0);
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += i + 1 < n ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

namespace {

// An inline binary DataArray: base64 of (UInt64 byte count, then the values).
template <class T>
std::string data_array(const char* type, const std::string& name, int components, const std::vector<T>& v) {
  std::vector<std::uint8_t> bytes(8 + v.size() * sizeof(T));
  const std::uint64_t count = v.size() * sizeof(T);
  std::memcpy(bytes.data(), &count, 8);
  if (!v.empty()) std::memcpy(bytes.data() + 8, v.data(), count);
  return fmt::format("        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"binary\">\n          {}\n        </DataArray>\n",
                     type, name, components, base64_encode(bytes.data(), bytes.size()));
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

}  // namespace

void write_vtp(const std::string& path, const stream::StreamHeader& h, const stream::StreamFrame& f) {
  const Snapshot& s = f.snapshot;
  const BeadState& b = s.beads;
  std::vector<double> pts, vel, ang, ori, radius;
  std::vector<std::int32_t> kind;
  std::vector<std::int64_t> id;
  auto add = [&](const Vec3& x, const Vec3& v, const Vec3& w, const Quat& q, double r, int k, std::int64_t i) {
    pts.insert(pts.end(), {x.x(), x.y(), x.z()});
    vel.insert(vel.end(), {v.x(), v.y(), v.z()});
    ang.insert(ang.end(), {w.x(), w.y(), w.z()});
    ori.insert(ori.end(), {q.w(), q.x(), q.y(), q.z()});
    radius.push_back(r);
    kind.push_back(k);
    id.push_back(i);
  };
  const double dx = h.setup_value("dx", 0);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const Quat q = i < b.q.size() ? b.q[i] : Quat::Identity();
    add(b.x[i], b.v[i], b.w[i], q, b.radius, kVtkBead, static_cast<std::int64_t>(i));
  }
  for (std::size_t i = 0; i < h.bead_particles.size() && i < b.size(); ++i) {
    const Quat q = i < b.q.size() ? b.q[i] : Quat::Identity();
    for (const auto& off : h.bead_particles[i]) {
      const Vec3 r = q * off.cast<double>();
      add(b.x[i] + r, b.v[i] + b.w[i].cross(r), b.w[i], q, 0.5 * dx, kVtkBeadParticle, static_cast<std::int64_t>(i));
    }
  }
  if (s.fluid) {
    const auto& fl = *s.fluid;
    for (std::size_t i = 0; i < fl.x.size(); ++i)
      add(fl.x[i].cast<double>(), fl.v[i].cast<double>(), Vec3::Zero(), Quat::Identity(), 0.5 * dx, kVtkFluid,
          f.fluid_ids.empty() ? static_cast<std::int64_t>(i) : static_cast<std::int64_t>(f.fluid_ids[i]));
  }
  const std::size_t n = radius.size();
  std::vector<std::int64_t> conn(n), offs(n);
  for (std::size_t i = 0; i < n; ++i) {
    conn[i] = static_cast<std::int64_t>(i);
    offs[i] = static_cast<std::int64_t>(i + 1);
  }
  prepare_output_file(path,
                      OutputMode::Truncate);  // (refuses a FIFO, socket, device or folder there)
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <FieldData>\n"
      << fmt::format("      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n", s.t)
      << fmt::format("      <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n", s.step)
      << fmt::format("      <DataArray type=\"Float64\" Name=\"field_phase\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n", s.field_phase)
      << "    </FieldData>\n"
      << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n, n)
      << "      <PointData Scalars=\"kind\" Vectors=\"velocity\">\n"
      << data_array("Int32", "kind", 1, kind) << data_array("Int64", "id", 1, id)
      << data_array("Float64", "radius", 1, radius) << data_array("Float64", "velocity", 3, vel)
      << data_array("Float64", "angular_velocity", 3, ang) << data_array("Float64", "orientation", 4, ori)
      << "      </PointData>\n"
      << "      <Points>\n" << data_array("Float64", "Points", 3, pts) << "      </Points>\n"
      << "      <Verts>\n" << data_array("Int64", "connectivity", 1, conn) << data_array("Int64", "offsets", 1, offs)
      << "      </Verts>\n"
      << "    </Piece>\n"
      << "  </PolyData>\n"
      << "</VTKFile>\n";
  out.flush();  // the buffer's last bytes: a full disk shows here
  if (!out) throw std::runtime_error(path + ": cannot write");
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& files) {
  prepare_output_file(path, OutputMode::Truncate);
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  for (const auto& [t, file] : files)
    out << fmt::format("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, xml_escape(file));
  out << "  </Collection>\n</VTKFile>\n";
  out.flush();  // the buffer's last bytes: a full disk shows here
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace magchain
