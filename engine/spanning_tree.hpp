// The backbone of a set of bead centres: their minimum spanning tree (Prim's algorithm
// on the complete graph of centre distances, O(N^2)). The chain diagnostics find the
// chain's bonds with it anew at each instant (fragments re-attach by their former ends,
// paper Fig. 3), and the renderer draws the same bonds.
#pragma once
#include <vector>

#include "engine/vec.hpp"

namespace magchain {

struct TreeEdge {
  int a, b;               // a joined the tree before b
  double squared_length;  // |x_a - x_b|^2
};

// The n - 1 edges in the order Prim adds them, starting from bead 0; among equally
// close candidates the lowest bead index wins, so the tree is deterministic. Empty for
// fewer than two centres.
std::vector<TreeEdge> minimum_spanning_tree(const Vec3s& x);

}  // namespace magchain
