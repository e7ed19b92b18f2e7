#include "engine/chain_diagnostics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/field.hpp"
#include "engine/spanning_tree.hpp"

namespace magchain {

namespace {

struct Edge {
  int a, b;
  double gap;
};

// The backbone's bonds with their surface gaps.
std::vector<Edge> backbone(const Vec3s& x, double radius) {
  std::vector<Edge> edges;
  for (const TreeEdge& e : minimum_spanning_tree(x))
    edges.push_back({e.a, e.b, std::sqrt(e.squared_length) - 2 * radius});
  return edges;
}

}  // namespace

ChainGeometry analyze_chain(const Vec3s& x, double radius, double psi, double threshold) {
  ChainGeometry g;
  const int n = static_cast<int>(x.size());
  if (n < 2) {
    g.fragments = n;
    return g;
  }
  // Positions that are not finite, or so large that their distances overflow (a run
  // that blew up; a stream frame read back), have no chain geometry: n fragments.
  for (const auto& p : x)
    if (!p.allFinite()) {
      g.fragments = n;
      return g;
    }
  const auto edges = backbone(x, radius);
  if (static_cast<int>(edges.size()) != n - 1) {
    g.fragments = n;
    return g;
  }
  g.min_gap = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      g.min_gap = std::min(g.min_gap, (x[i] - x[j]).norm() - 2 * radius);
  g.max_gap = -std::numeric_limits<double>::infinity();
  g.fragments = 1;
  for (const auto& e : edges) {
    g.max_gap = std::max(g.max_gap, e.gap);
    if (e.gap >= threshold) ++g.fragments;
  }
  if (g.fragments != 1) return g;

  // Order the backbone as a path, if it is one.
  std::vector<std::vector<int>> adj(n);
  for (const auto& e : edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  int end = -1;
  for (int i = 0; i < n; ++i) {
    if (adj[i].size() > 2) return g;
    if (adj[i].size() == 1 && end < 0) end = i;
  }
  if (end < 0) return g;
  // Start from the end with the lower index so the order is deterministic.
  g.path.push_back(end);
  for (int prev = -1, cur = end; static_cast<int>(g.path.size()) < n;) {
    const int next = adj[cur][0] != prev ? adj[cur][0] : adj[cur][1];
    g.path.push_back(next);
    prev = cur;
    cur = next;
  }
  for (int k = 0; k + 1 < n; ++k) {
    const Vec3 d = x[g.path[k + 1]] - x[g.path[k]];
    g.bond_gaps.push_back(d.norm() - 2 * radius);
    g.bond_lags.push_back(line_lag(psi, d));
  }
  const int c = n / 2;
  const Vec3 central =
      n % 2 == 1 ? x[g.path[c + 1]] - x[g.path[c - 1]] : x[g.path[c]] - x[g.path[c - 1]];
  g.central_angle = line_lag(psi, central);
  g.end_lag = 0.5 * (g.bond_lags.front() + g.bond_lags.back());

  // Principal axis of the centres in the x-z plane.
  Vec3 mean = Vec3::Zero();
  for (const auto& p : x) mean += p;
  mean /= n;
  double sxx = 0, szz = 0, sxz = 0;
  for (const auto& p : x) {
    const Vec3 d = p - mean;
    sxx += d.x() * d.x();
    szz += d.z() * d.z();
    sxz += d.x() * d.z();
  }
  const double axis = 0.5 * std::atan2(2 * sxz, sxx - szz);
  g.chain_lag = line_lag(psi, field_direction(axis));
  return g;
}

bool BreakupTracker::is_central_bond(int bond, int n) {
  if (n % 2 == 1) return bond == n / 2 || bond == n / 2 + 1;
  return bond == n / 2;
}

const ChainEvent* BreakupTracker::first_breakup() const {
  for (const auto& e : m_.events)
    if (e.kind == ChainEvent::Breakup) return &e;
  return nullptr;
}

void BreakupTracker::update(double t, const ChainGeometry& g, const Vec3s& x, double radius) {
  // The first state is where the run starts: beads placed apart (beads.layout =
  // "positions") are separate from the start, not broken at t = 0.
  if (m_.fragments == 0) m_.fragments = g.fragments;
  if (g.fragments > m_.fragments) {
    m_.breakups += g.fragments - m_.fragments;
    ChainEvent e{ChainEvent::Breakup, t, 0, {-1, -1}, g.fragments};
    // Which bond of the last intact chain opened: the widest of its bonds now.
    if (m_.last_path.size() == x.size() && m_.fragments == 1) {
      double widest = -1;
      for (std::size_t k = 0; k + 1 < m_.last_path.size(); ++k) {
        const double gap = (x[m_.last_path[k + 1]] - x[m_.last_path[k]]).norm() - 2 * radius;
        if (gap > widest) {
          widest = gap;
          e.bond = static_cast<int>(k) + 1;
          e.beads = {m_.last_path[k], m_.last_path[k + 1]};
        }
      }
    }
    m_.events.push_back(e);
  } else if (g.fragments < m_.fragments) {
    m_.reattachments += m_.fragments - g.fragments;
    m_.events.push_back({ChainEvent::Reattachment, t, 0, {-1, -1}, g.fragments});
  }
  m_.fragments = g.fragments;
  if (g.fragments == 1 && !g.path.empty()) m_.last_path = g.path;
}

}  // namespace magchain
