// Cut graph: a set of interior edges that, together with the boundary, cuts every
// connected component into one topological disk passing through all cones
// [CLW16 §4.1, §7.2]. Tree–cotree construction (Eppstein 2003, Erickson–Whittlesey 2005):
// primal BFS tree T (boundary loops contracted), dual spanning tree D of the edges not in T,
// leftover edges L (exactly 2g per component), cut = T ∪ L, then dangling branches that end
// at a non-cone vertex are pruned. Invariant: the cut mesh of every component is a disk.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "kernels/expected.h"
#include "layout/cut_mesh.h"
#include "mesh/mesh.h"

namespace bdflat::layout {

using mesh::Index;

inline constexpr uint8_t kCone = 1;          // is_cone value: a cone
inline constexpr uint8_t kFullTurnCone = 2;  // is_cone value: a cone of 2πk, k >= 2

// kFullTurnCone if θ̂ is within tol_abs of 2πk for an integer k >= 2, else kCone.
[[nodiscard]] inline uint8_t full_turn_flag(double theta_hat, double tol_abs = 1e-9) {
  const double k = std::round(theta_hat / (2.0 * std::numbers::pi));
  return k >= 2.0 && std::abs(theta_hat - k * 2.0 * std::numbers::pi) <= tol_abs ? kFullTurnCone
                                                                                 : kCone;
}

struct CutSettings {
  bool prune_dangling = true;  // remove tree branches ending at a non-cone, non-boundary vertex

  [[nodiscard]] Status validate() const;
};

struct CutGraph {
  Index num_cut_edges = 0;                      // number of edges with cut_mesh.edge_is_cut[e] = 1
  std::vector<Index> component_leftover_edges;  // per component: |E \ (T ∪ D ∪ boundary)| = 2g
  std::vector<Index> component_root_vertex;     // per component: BFS root of T (first vertex of
                                                // the first boundary loop, else first cone,
                                                // else smallest vertex)
  CutMesh cut_mesh;  // the per-edge cut flags and the surface split along them (cut_mesh.h)
};

// is_cone: per vertex (size topo.num_vertices), kCone if the vertex must lie on the cut (its
// target angle is not flat), kFullTurnCone if its target is 2πk, k >= 2: such a cone of a closed
// component gets cut degree >= 2 (at a leaf its seam would be the identity and its 2πk of angle
// would wrap one point k times). Boundary vertices are on the cut anyway. Deterministic: the result
// depends only on the input arrays (indices, not geometry).
//
// Degenerate inputs: a closed genus-0 component with <= 1 cone admits no flat cone metric
// (Gauss–Bonnet needs the cone curvatures to sum to 4π); its cut is then kept at a path of
// two edges (a disk with a four-edge boundary) instead of being pruned to nothing. The same
// two-edge minimum applies to a closed genus-0 component whose only two cones are adjacent
// (the cut then has one dangling edge): a one-edge cut is no simplicial disk.
//
// Errors: kInvalidArgument if is_cone has the wrong size or settings are invalid;
// kInvalidMesh if topo is internally inconsistent (array sizes).
Expected<CutGraph> compute_cut_graph(const mesh::Topology& topo,
                                     const std::vector<uint8_t>& is_cone,
                                     const CutSettings& settings = {});

// Cone flags from per-vertex target angle sums θ̂ (io::ConeTargets::theta_hat; NaN = free):
// kCone (or kFullTurnCone) at interior vertices with |θ̂ − 2π| > tol_abs. Boundary vertices get 0
// (they lie on the cut anyway). Errors: kInvalidArgument if the size is not topo.num_vertices.
Expected<std::vector<uint8_t>> cone_flags(const mesh::Topology& topo,
                                          const std::vector<double>& theta_hat,
                                          double tol_abs = 1e-9);

}  // namespace bdflat::layout
