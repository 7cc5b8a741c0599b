// build_topology(): validate a triangle soup (manifold, orientable, finite,
// non-degenerate) and build its halfedge connectivity (mesh.h convention
// h = 3f + k opposite corner k). Invariant of the result: twin(twin(h)) == h,
// next^3 == id, every referenced vertex has exactly one fan of faces.
// Deterministic: edges are numbered in order of first appearance (h = 0, 1, ...).
#pragma once

#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::mesh {

struct TopologyOptions {
  bool check_geometry = true;              // reject NaN/Inf coordinates and zero-area faces
  double relative_area_tolerance = 1e-14;  // zero-area: area < tol * (bbox diagonal)^2

  [[nodiscard]] Status validate() const;
};

// Where a validation error is (so readers can map it back to a file line).
struct TopologyIssue {
  Index face = kInvalid;    // the face to blame (the later one when two faces clash)
  Index vertex = kInvalid;  // the vertex to blame when no face is (NaN, non-manifold vertex)
};

// Validates `mesh` and builds its topology. Errors (ErrorCode::kInvalidMesh) name the
// offending face / vertex / edge; *issue (if not null) gets their indices. Non-fatal
// findings (unreferenced vertices) are appended to *warnings when it is not null.
Expected<Topology> build_topology(const Mesh& mesh,
                                  const TopologyOptions& options,
                                  std::vector<std::string>* warnings = nullptr,
                                  TopologyIssue* issue = nullptr);
Expected<Topology> build_topology(const Mesh& mesh, std::vector<std::string>* warnings = nullptr);

// Rotation around a vertex. For an outgoing halfedge h (tail v) of a ccw face:
//   ccw neighbour: twin(prev(h)),  cw neighbour: next(twin(h)); kInvalid across the boundary.
[[nodiscard]] Index ccw_outgoing(const Topology& topo, Index h);
[[nodiscard]] Index cw_outgoing(const Topology& topo, Index h);

// Outgoing halfedges of v in ccw order, starting at topo.vertex_halfedge[v] (for a boundary
// vertex: the boundary halfedge leaving v, so the list ends at the face whose incoming
// halfedge is on the boundary). Empty for unreferenced vertices. One per incident face.
[[nodiscard]] std::vector<Index> outgoing_halfedges(const Topology& topo, Index v);
// Faces around v, in the order of outgoing_halfedges().
[[nodiscard]] std::vector<Index> vertex_faces(const Topology& topo, Index v);
// Neighbouring vertices of v in ccw order; for boundary vertices valence = #faces + 1.
[[nodiscard]] std::vector<Index> vertex_neighbors(const Topology& topo, Index v);
// Per vertex its component id (kInvalid for unreferenced vertices).
[[nodiscard]] std::vector<Index> vertex_components(const Topology& topo);

}  // namespace bdflat::mesh
