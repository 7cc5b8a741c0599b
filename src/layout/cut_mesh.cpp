// Cut mesh construction: per vertex, walk its fan ccw (next outgoing halfedge of h is
// twin(prev(h)), mesh.h convention) and start a new copy at every cut edge.
#include "layout/cut_mesh.h"

#include <algorithm>
#include <string>

namespace bdflat::layout {

using mesh::Index;
using mesh::kInvalid;

namespace detail {

Status check_topology_arrays(const mesh::Topology& topo) {
  const auto nf = static_cast<size_t>(topo.num_faces);
  const auto nh = 3 * nf;
  const auto ne = static_cast<size_t>(topo.num_edges);
  const auto nv = static_cast<size_t>(topo.num_vertices);
  const auto nc = static_cast<size_t>(topo.num_components);
  if (topo.num_faces < 0 || topo.num_edges < 0 || topo.num_vertices < 0 ||
      topo.num_components < 0 || topo.faces.size() != nf || topo.twin.size() != nh ||
      topo.halfedge_edge.size() != nh || topo.face_edges.size() != nf ||
      topo.edge_vertices.size() != ne || topo.edge_halfedges.size() != ne ||
      topo.vertex_on_boundary.size() != nv || topo.face_component.size() != nf ||
      topo.component_genus.size() != nc || topo.component_boundary_loops.size() != nc) {
    return make_error(ErrorCode::kInvalidMesh,
                      "layout: Topology arrays have inconsistent sizes (not built by "
                      "mesh::build_topology?)");
  }
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const Index v = topo.faces[f][static_cast<size_t>(k)];
      const Index e = topo.face_edges[f][static_cast<size_t>(k)];
      const Index t = topo.twin[3 * f + static_cast<size_t>(k)];
      if (v < 0 || static_cast<size_t>(v) >= nv || e < 0 || static_cast<size_t>(e) >= ne ||
          (t != kInvalid && (t < 0 || static_cast<size_t>(t) >= nh)) ||
          topo.face_component[f] < 0 || static_cast<size_t>(topo.face_component[f]) >= nc) {
        return make_error(ErrorCode::kInvalidMesh,
                          "layout: Topology index out of range at face " + std::to_string(f));
      }
    }
  }
  return ok();
}

}  // namespace detail

namespace {

// Per vertex the halfedge the ccw walk starts from: the boundary halfedge leaving v (its
// fan is then walked from one boundary side to the other), else the smallest outgoing one.
std::vector<Index> walk_starts(const mesh::Topology& topo) {
  std::vector<Index> start(static_cast<size_t>(topo.num_vertices), kInvalid);
  for (Index h = 0; h < topo.num_halfedges(); ++h) {
    auto& s = start[static_cast<size_t>(topo.tail(h))];
    if (s == kInvalid || topo.twin[static_cast<size_t>(h)] == kInvalid) s = h;
  }
  return start;
}

// Outgoing halfedges of the vertex tail(start) in ccw order; empty if the walk does not
// close or end within max_steps (broken topology).
std::vector<Index> ccw_fan(const mesh::Topology& topo, Index start, Index max_steps) {
  std::vector<Index> fan;
  Index h = start;
  do {
    fan.push_back(h);
    if (static_cast<Index>(fan.size()) > max_steps) return {};
    h = topo.twin[static_cast<size_t>(mesh::prev_halfedge(h))];
  } while (h != kInvalid && h != start);
  return fan;
}

}  // namespace

Expected<CutMesh> build_cut_mesh(const mesh::Topology& topo,
                                 const std::vector<uint8_t>& edge_is_cut) {
  if (Status s = detail::check_topology_arrays(topo); !s) return s.error();
  if (edge_is_cut.size() != static_cast<size_t>(topo.num_edges)) {
    return make_error(ErrorCode::kInvalidArgument, "build_cut_mesh: edge_is_cut has " +
                                                       std::to_string(edge_is_cut.size()) +
                                                       " entries, expected one per edge (" +
                                                       std::to_string(topo.num_edges) + ")");
  }
  auto cut_at = [&](Index h) {
    return edge_is_cut[static_cast<size_t>(topo.halfedge_edge[static_cast<size_t>(h)])] != 0 &&
           topo.twin[static_cast<size_t>(h)] != kInvalid;
  };
  CutMesh cm;
  cm.edge_is_cut.assign(static_cast<size_t>(topo.num_edges), 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    cm.edge_is_cut[static_cast<size_t>(e)] =
        edge_is_cut[static_cast<size_t>(e)] != 0 &&
        topo.edge_halfedges[static_cast<size_t>(e)][1] != kInvalid;
  }
  cm.face_cut_vertices.assign(static_cast<size_t>(topo.num_faces), {kInvalid, kInvalid, kInvalid});
  cm.vertex_num_copies.assign(static_cast<size_t>(topo.num_vertices), 0);
  const std::vector<Index> start = walk_starts(topo);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (start[static_cast<size_t>(v)] == kInvalid) continue;  // unreferenced
    std::vector<Index> fan = ccw_fan(topo, start[static_cast<size_t>(v)], topo.num_halfedges());
    if (fan.empty()) {
      return make_error(ErrorCode::kInvalidMesh, "build_cut_mesh: the face fan of vertex " +
                                                     std::to_string(v) +
                                                     " does not close (broken twin array)");
    }
    const bool on_boundary = topo.twin[static_cast<size_t>(fan.front())] == kInvalid;
    if (!on_boundary) {  // rotate so that the walk starts at the first cut edge, if any
      size_t first = 0;
      while (first < fan.size() && !cut_at(fan[first])) ++first;
      if (first < fan.size())
        std::rotate(fan.begin(), fan.begin() + static_cast<long>(first), fan.end());
    }
    Index copy = kInvalid;
    for (size_t i = 0; i < fan.size(); ++i) {
      if (i == 0 || cut_at(fan[i])) {
        copy = cm.num_cut_vertices++;
        cm.cut_vertex_vertex.push_back(v);
        ++cm.vertex_num_copies[static_cast<size_t>(v)];
      }
      const Index h = fan[i];
      // The tail of h = 3f+k is corner (k+1)%3 of face f.
      cm.face_cut_vertices[static_cast<size_t>(mesh::halfedge_face(h))]
                          [static_cast<size_t>((mesh::halfedge_corner(h) + 1) % 3)] = copy;
    }
  }
  return cm;
}

}  // namespace bdflat::layout
