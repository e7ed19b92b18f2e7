#include "engine/checkpoint.hpp"

#include <cstring>

#include "engine/chain_run.hpp"

namespace magchain {

namespace {

constexpr char kMagic[8] = {'M', 'G', 'C', 'H', 'K', 'P', 'T', '1'};
constexpr std::size_t kSizeOffset = 16;
constexpr std::size_t kHeaderBytes = 24;  // magic, version, flags, size
constexpr std::uint32_t kFlagChain = 1;

std::size_t write_header(CheckpointWriter& w, const Simulation& sim, bool chain) {
  for (char c : kMagic) w.put(c);
  w.put<std::uint32_t>(kCheckpointVersion);
  w.put<std::uint32_t>(chain ? kFlagChain : 0);
  w.put<std::uint64_t>(0);  // the size, patched at the end
  w.put_string(sim.model_name());
  return kSizeOffset;
}

void write_chain(CheckpointWriter& w, const ChainProgress& c) {
  const auto& m = c.tracker.memory();
  w.put<std::uint8_t>(c.started ? 1 : 0);
  w.put<std::int32_t>(m.fragments);
  w.put<std::int32_t>(m.breakups);
  w.put<std::int32_t>(m.reattachments);
  std::vector<std::int32_t> path(m.last_path.begin(), m.last_path.end());
  w.put_array(path);
  w.put<std::uint64_t>(m.events.size());
  for (const auto& e : m.events) {
    w.put<std::int32_t>(static_cast<std::int32_t>(e.kind));
    w.put(e.t);
    w.put<std::int32_t>(e.bond);
    w.put<std::int32_t>(e.beads[0]);
    w.put<std::int32_t>(e.beads[1]);
    w.put<std::int32_t>(e.fragments);
  }
  std::vector<double> lt, lv;
  for (const auto& [t, l] : c.lags) {
    lt.push_back(t);
    lv.push_back(l);
  }
  w.put_array(lt);
  w.put_array(lv);
  w.put_array(c.central);
}

ChainProgress read_chain(CheckpointReader& r) {
  ChainProgress c;
  BreakupTracker::Memory m;
  c.started = r.get<std::uint8_t>("chain.started") != 0;
  m.fragments = r.get<std::int32_t>("chain.fragments");
  m.breakups = r.get<std::int32_t>("chain.breakups");
  m.reattachments = r.get<std::int32_t>("chain.reattachments");
  const auto path = r.get_array<std::int32_t>("chain.last_path");
  m.last_path.assign(path.begin(), path.end());
  const auto events = r.get_count("chain.events", CheckpointReader::kAny, 5 * 4 + 8);
  for (std::uint64_t k = 0; k < events; ++k) {
    const std::size_t at = r.offset();
    const auto kind = r.get<std::int32_t>("chain.events.kind");
    if (kind != ChainEvent::Breakup && kind != ChainEvent::Reattachment)
      r.fail(at, "chain.events.kind: unknown event kind " + std::to_string(kind));
    ChainEvent e{static_cast<ChainEvent::Kind>(kind), 0, 0, {-1, -1}, 0};
    e.t = r.get<double>("chain.events.t");
    e.bond = r.get<std::int32_t>("chain.events.bond");
    e.beads[0] = r.get<std::int32_t>("chain.events.beads");
    e.beads[1] = r.get<std::int32_t>("chain.events.beads");
    e.fragments = r.get<std::int32_t>("chain.events.fragments");
    m.events.push_back(e);
  }
  c.tracker = BreakupTracker(std::move(m));
  const auto lt = r.get_array<double>("chain.lags.t");
  const auto lv = r.get_array<double>("chain.lags.lag", lt.size());
  for (std::size_t k = 0; k < lt.size(); ++k) c.lags.emplace_back(lt[k], lv[k]);
  c.central = r.get_array<double>("chain.central");
  return c;
}

std::vector<std::uint8_t> save(const Simulation& sim, const ChainProgress* chain) {
  CheckpointWriter w;
  write_header(w, sim, chain != nullptr);
  if (chain) write_chain(w, *chain);
  sim.write_state(w);
  w.patch<std::uint64_t>(kSizeOffset, w.size());
  return std::move(w.bytes());
}

}  // namespace

CheckpointHeader read_checkpoint_header(const std::uint8_t* data, std::size_t size) {
  CheckpointReader r(data, size);
  if (size < sizeof kMagic || std::memcmp(data, kMagic, sizeof kMagic) != 0)
    r.fail(0, size < sizeof kMagic ? "truncated: " + std::to_string(size) +
                                         " bytes, shorter than the magic number"
                                   : "bad magic number: not a magchain checkpoint");
  for (std::size_t k = 0; k < sizeof kMagic; ++k) r.get<char>("magic");
  CheckpointHeader h;
  h.version = r.get<std::uint32_t>("version");
  if (h.version != kCheckpointVersion)
    r.fail(8, "unsupported version " + std::to_string(h.version) + " (this build reads version " +
                  std::to_string(kCheckpointVersion) + ")");
  const auto flags = r.get<std::uint32_t>("flags");
  if (flags & ~kFlagChain) r.fail(12, "unknown flags " + std::to_string(flags));
  h.has_chain = (flags & kFlagChain) != 0;
  h.size = r.get<std::uint64_t>("size");
  if (h.size < size)
    r.fail(h.size, "trailing bytes: the header says " + std::to_string(h.size) + " bytes, the blob has " +
                       std::to_string(size));
  if (h.size > size)
    r.fail(size, "truncated: the header says " + std::to_string(h.size) + " bytes, the blob has " +
                     std::to_string(size));
  h.model = r.get_string("model", 64);
  return h;
}

std::vector<std::uint8_t> save_checkpoint(const Simulation& sim) { return save(sim, nullptr); }

std::vector<std::uint8_t> save_checkpoint(const Simulation& sim, const ChainProgress& chain) {
  return save(sim, &chain);
}

void restore_checkpoint(Simulation& sim, const std::uint8_t* data, std::size_t size) {
  restore_checkpoint(sim, data, size, nullptr);
}

bool restore_checkpoint(Simulation& sim, const std::uint8_t* data, std::size_t size,
                        ChainProgress* chain) {
  const CheckpointHeader h = read_checkpoint_header(data, size);
  if (h.model != sim.model_name())
    throw CheckpointError(kHeaderBytes, "model \"" + h.model + "\", but this simulation is \"" +
                                            sim.model_name() + "\"");
  CheckpointReader r(data, size);
  const std::size_t body = kHeaderBytes + 4 + h.model.size();
  for (std::size_t k = 0; k < body; ++k) r.get<char>("header");
  // The chain section comes first and is read into a local; read_state then checks
  // the whole state (up to the end of the blob) before it changes the simulation.
  ChainProgress progress;
  if (h.has_chain) progress = read_chain(r);
  sim.read_state(r);
  if (chain && h.has_chain) *chain = std::move(progress);
  return h.has_chain;
}

// ---- the common part, written and read by every model's write_state / read_state ----

void Simulation::write_common(CheckpointWriter& w) const {
  w.put(state_.t);
  w.put(state_.step);
  w.put(state_.field_phase);
  w.put(omega_);
  w.put(setup_.dt);
  w.put(stats_.substeps);
  w.put<std::int32_t>(stats_.max_substeps);
  w.put(stats_.sweeps);
  w.put(stats_.unconverged);
  const BeadState& b = state_.beads;
  w.put(b.radius);
  w.put(b.mass);
  w.put(b.inertia);
  w.put_vec3s(b.x);
  w.put_vec3s(b.v);
  w.put_vec3s(b.w);
  w.put_quats(b.q);
}

void Simulation::read_common_only(CheckpointReader& in) {
  CommonState c = read_common(in);
  in.expect_end();
  apply_common(std::move(c));
}

Simulation::CommonState Simulation::read_common(CheckpointReader& r) const {
  CommonState c;
  c.state.t = r.get<double>("t");
  c.state.step = r.get<std::int64_t>("step");
  c.state.field_phase = r.get<double>("field_phase");
  c.omega = r.get<double>("omega");
  const std::size_t dt_at = r.offset();
  const double dt = r.get<double>("dt");
  if (std::memcmp(&dt, &setup_.dt, sizeof dt) != 0)
    r.fail(dt_at, "dt: the checkpoint's time step " + std::to_string(dt) +
                      " differs from this simulation's " + std::to_string(setup_.dt) +
                      " (another time.dt, or time.rotations/duration with an automatic dt)");
  c.stats.substeps = r.get<std::int64_t>("stats.substeps");
  c.stats.max_substeps = r.get<std::int32_t>("stats.max_substeps");
  c.stats.sweeps = r.get<std::int64_t>("stats.sweeps");
  c.stats.unconverged = r.get<std::int64_t>("stats.unconverged");
  BeadState& b = c.state.beads;
  b.radius = r.get<double>("beads.radius");
  b.mass = r.get<double>("beads.mass");
  b.inertia = r.get<double>("beads.inertia");
  const std::uint64_t n = state_.beads.size();
  b.x = r.get_vec3s("beads.x", n);
  b.v = r.get_vec3s("beads.v", n);
  b.w = r.get_vec3s("beads.w", n);
  b.q = r.get_quats("beads.q", n);
  return c;
}

void Simulation::apply_common(CommonState c) {
  state_ = std::move(c.state);
  stats_ = c.stats;
  omega_ = c.omega;
}

}  // namespace magchain
