// check_topology_invariants(): an independent consistency check of a built Topology
// (the Manifold `CheckStrictly` idea), used by tests and debug builds:
// twin(twin(h)) == h, twins run in opposite directions, next^3 == id, edge tables agree
// with halfedges, vertex_halfedge leaves its vertex (boundary: is a boundary halfedge),
// boundary loops are closed chains of boundary halfedges, component stats add up.
#pragma once

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::mesh {

// ok() or ErrorCode::kInternal naming the first broken invariant.
[[nodiscard]] Status check_topology_invariants(const Topology& topo);

}  // namespace bdflat::mesh
