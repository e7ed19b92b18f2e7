#include "engine/spanning_tree.hpp"

#include <limits>

namespace magchain {

std::vector<TreeEdge> minimum_spanning_tree(const Vec3s& x) {
  const std::size_t n = x.size();
  std::vector<TreeEdge> edges;
  if (n < 2) return edges;
  std::vector<bool> in(n, false);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<int> from(n, -1);
  best[0] = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t u = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!in[i] && (u == n || best[i] < best[u])) u = i;
    in[u] = true;
    if (from[u] >= 0) edges.push_back({from[u], static_cast<int>(u), best[u]});
    for (std::size_t i = 0; i < n; ++i) {
      if (in[i]) continue;
      const double d2 = (x[i] - x[u]).squaredNorm();
      if (d2 < best[i]) {
        best[i] = d2;
        from[i] = static_cast<int>(u);
      }
    }
  }
  return edges;
}

}  // namespace magchain
