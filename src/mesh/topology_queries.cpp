// Rotation queries on a built Topology (declared in mesh/topology.h): ccw/cw steps
// around a vertex, its outgoing halfedges, faces and neighbours in ccw order.
#include <vector>

#include "mesh/topology.h"

namespace bdflat::mesh {

Index ccw_outgoing(const Topology& topo, Index h) {
  return topo.twin[static_cast<size_t>(prev_halfedge(h))];
}

Index cw_outgoing(const Topology& topo, Index h) {
  const Index t = topo.twin[static_cast<size_t>(h)];
  return t == kInvalid ? kInvalid : next_halfedge(t);
}

std::vector<Index> outgoing_halfedges(const Topology& topo, Index v) {
  std::vector<Index> out;
  const Index start = topo.vertex_halfedge[static_cast<size_t>(v)];
  if (start == kInvalid) return out;
  Index h = start;
  do {
    out.push_back(h);
    h = ccw_outgoing(topo, h);
  } while (h != kInvalid && h != start);
  return out;
}

std::vector<Index> vertex_faces(const Topology& topo, Index v) {
  std::vector<Index> faces = outgoing_halfedges(topo, v);
  for (Index& h : faces) h = halfedge_face(h);
  return faces;
}

std::vector<Index> vertex_neighbors(const Topology& topo, Index v) {
  const std::vector<Index> out = outgoing_halfedges(topo, v);
  std::vector<Index> nbrs;
  nbrs.reserve(out.size() + 1);
  for (Index h : out) nbrs.push_back(topo.head(h));
  if (!out.empty() && topo.vertex_on_boundary[static_cast<size_t>(v)] != 0) {
    nbrs.push_back(topo.tail(prev_halfedge(out.back())));
  }
  return nbrs;
}

std::vector<Index> vertex_components(const Topology& topo) {
  std::vector<Index> comp(static_cast<size_t>(topo.num_vertices), kInvalid);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    const Index h = topo.vertex_halfedge[static_cast<size_t>(v)];
    if (h != kInvalid)
      comp[static_cast<size_t>(v)] = topo.face_component[static_cast<size_t>(halfedge_face(h))];
  }
  return comp;
}

}  // namespace bdflat::mesh
