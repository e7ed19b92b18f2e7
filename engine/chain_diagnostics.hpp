// Diagnostics of a chain (paper Sec. IV A, docs/physics.md): bond gaps and angles, the
// angle theta of the central bead with its neighbours relative to B (Fig. 3), the
// phase lag of the whole chain, breakup (a bond is broken when its surface gap
// reaches breakup_factor times its equilibrium value), fragments, first breakup
// and re-attachment events.
//
// Bonds are not tied to the initial order of the beads: fragments re-attach by
// their former ends after half a turn (Fig. 3), so the chain's backbone is found
// anew at each instant as the minimum spanning tree of the bead centres. Fragments
// are the components left when the backbone's bonds at or above the threshold are
// cut (single linkage), which is the same as the components of all close pairs.
#pragma once
#include <array>
#include <limits>
#include <utility>
#include <vector>

#include "engine/vec.hpp"

namespace magchain {

struct ChainGeometry {
  int fragments = 1;
  double max_gap = 0;  // widest backbone bond (surface gap)
  double min_gap = 0;  // closest pair (surface gap)
  // Bead indices in chain order when the chain is intact and its backbone is a
  // simple path; empty otherwise. bond_gaps/bond_lags follow that order.
  std::vector<int> path;
  std::vector<double> bond_gaps, bond_lags;
  double central_angle = std::numeric_limits<double>::quiet_NaN();  // theta, signed lag
  double chain_lag = std::numeric_limits<double>::quiet_NaN();      // principal axis lag
  double end_lag = std::numeric_limits<double>::quiet_NaN();        // mean lag of end bonds
};

// psi: field angle; threshold: surface gap at which a bond counts as broken.
ChainGeometry analyze_chain(const Vec3s& x, double radius, double psi, double threshold);

struct ChainEvent {
  enum Kind { Breakup, Reattachment } kind;
  double t;
  int bond;                  // breakup: 1-based bond index along the last intact chain
  std::array<int, 2> beads;  // breakup: the beads of that bond
  int fragments;             // after the event
};

class BreakupTracker {
 public:
  // What the tracker carries from one update to the next (for exact checkpoints).
  struct Memory {
    int fragments = 0;  // 0: no state observed yet (the first one is the baseline)
    int breakups = 0, reattachments = 0;
    std::vector<int> last_path;
    std::vector<ChainEvent> events;
  };

  BreakupTracker() = default;
  explicit BreakupTracker(Memory memory) : m_(std::move(memory)) {}
  const Memory& memory() const { return m_; }
  // x: the bead centres the geometry g was computed from.
  void update(double t, const ChainGeometry& g, const Vec3s& x, double radius);

  bool broke() const { return m_.breakups > 0; }
  int breakups() const { return m_.breakups; }
  int reattachments() const { return m_.reattachments; }
  const std::vector<ChainEvent>& events() const { return m_.events; }
  const ChainEvent* first_breakup() const;
  // Whether a 1-based bond index is one of the central bonds of an N-bead chain
  // (the two bonds of the central bead for odd N, the middle bond for even N).
  static bool is_central_bond(int bond, int n);

 private:
  Memory m_;
};

}  // namespace magchain
