// Cut mesh: the surface split along a set of cut edges [CLW16 §4.1: S -> S_c]. Every vertex
// becomes one copy ("cut vertex") per wedge of its face fan between consecutive cut or
// boundary edges; an uncut vertex keeps one copy. Invariant: two faces sharing an uncut
// interior edge share both cut vertices of that edge; across a cut edge they share at most
// one (an end of the cut, e.g. a cone of cut degree 1, keeps a single copy).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::layout {

struct CutMesh {
  std::vector<uint8_t> edge_is_cut;  // per edge: 1 if the surface is split along it
                                     // (interior edges only; boundary edges are 0)
  mesh::Index num_cut_vertices = 0;
  std::vector<mesh::Tri> face_cut_vertices;    // per face: cut vertex of corner k (= OBJ `vt`
                                               // index of that corner, 0-based)
  std::vector<mesh::Index> cut_vertex_vertex;  // per cut vertex: the original vertex
  std::vector<mesh::Index> vertex_num_copies;  // per original vertex: number of cut vertices
                                               // (0 for unreferenced vertices)
};

// Splits `topo` along the interior edges with edge_is_cut[e] != 0 (flags on boundary edges
// are ignored). Cut vertices are numbered by original vertex, then by wedge in ccw order
// starting after the first cut (or boundary) edge met from the smallest outgoing halfedge.
// Errors: kInvalidArgument if edge_is_cut has the wrong size; kInvalidMesh if topo is
// internally inconsistent.
Expected<CutMesh> build_cut_mesh(const mesh::Topology& topo,
                                 const std::vector<uint8_t>& edge_is_cut);

namespace detail {
// Checks the array sizes of a Topology that the layout module relies on.
[[nodiscard]] Status check_topology_arrays(const mesh::Topology& topo);
}  // namespace detail

}  // namespace bdflat::layout
