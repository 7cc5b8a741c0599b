// check_topology_invariants(): recomputes every derived table of a Topology from
// faces + twin and compares. Written independently of build_topology() (no sorting,
// plain counting) so that a bug there is not mirrored here.
#include "mesh/topology_checks.h"

#include <string>
#include <vector>

namespace bdflat::mesh {
namespace {

using std::to_string;

Error broken(const std::string& what) {
  return make_error(ErrorCode::kInternal, "topology invariant: " + what);
}

Status check_sizes(const Topology& t) {
  const auto nh = static_cast<size_t>(t.num_halfedges());
  const auto nv = static_cast<size_t>(t.num_vertices);
  const auto ne = static_cast<size_t>(t.num_edges);
  const auto nf = static_cast<size_t>(t.num_faces);
  if (t.faces.size() != nf || t.twin.size() != nh || t.halfedge_edge.size() != nh ||
      t.face_edges.size() != nf || t.edge_vertices.size() != ne || t.edge_halfedges.size() != ne ||
      t.vertex_halfedge.size() != nv || t.vertex_on_boundary.size() != nv ||
      t.vertex_referenced.size() != nv || t.face_component.size() != nf) {
    return broken("table sizes disagree with counts");
  }
  const auto nc = static_cast<size_t>(t.num_components);
  if (t.component_euler.size() != nc || t.component_genus.size() != nc ||
      t.component_boundary_loops.size() != nc) {
    return broken("per-component tables disagree with num_components");
  }
  return ok();
}

Status check_halfedges(const Topology& t) {
  for (Index h = 0; h < t.num_halfedges(); ++h) {
    if (next_halfedge(next_halfedge(next_halfedge(h))) != h)
      return broken("next^3 != id at h=" + to_string(h));
    if (prev_halfedge(next_halfedge(h)) != h)
      return broken("prev(next(h)) != h at h=" + to_string(h));
    const Index o = t.twin[static_cast<size_t>(h)];
    if (o != kInvalid) {
      if (o < 0 || o >= t.num_halfedges() || o == h)
        return broken("twin out of range at h=" + to_string(h));
      if (t.twin[static_cast<size_t>(o)] != h)
        return broken("twin(twin(h)) != h at h=" + to_string(h));
      if (t.tail(o) != t.head(h) || t.head(o) != t.tail(h))
        return broken("twin not reversed at h=" + to_string(h));
      if (t.halfedge_edge[static_cast<size_t>(o)] != t.halfedge_edge[static_cast<size_t>(h)]) {
        return broken("twins on different edges at h=" + to_string(h));
      }
    }
    const Index e = t.halfedge_edge[static_cast<size_t>(h)];
    if (e < 0 || e >= t.num_edges) return broken("halfedge_edge out of range at h=" + to_string(h));
    if (t.face_edges[static_cast<size_t>(h / 3)][static_cast<size_t>(h % 3)] != e) {
      return broken("face_edges disagrees with halfedge_edge at h=" + to_string(h));
    }
    const auto& ev = t.edge_vertices[static_cast<size_t>(e)];
    const Index a = t.tail(h) < t.head(h) ? t.tail(h) : t.head(h);
    const Index b = t.tail(h) < t.head(h) ? t.head(h) : t.tail(h);
    if (ev[0] != a || ev[1] != b) return broken("edge_vertices wrong for edge " + to_string(e));
    const auto& eh = t.edge_halfedges[static_cast<size_t>(e)];
    if (eh[0] != h && eh[1] != h) return broken("edge_halfedges misses h=" + to_string(h));
    if ((eh[1] == kInvalid) != (o == kInvalid))
      return broken("boundary edge mismatch at e=" + to_string(e));
  }
  return ok();
}

Status check_vertices(const Topology& t) {
  std::vector<uint8_t> ref(static_cast<size_t>(t.num_vertices), 0),
      bdry(static_cast<size_t>(t.num_vertices), 0);
  for (Index h = 0; h < t.num_halfedges(); ++h) {
    ref[static_cast<size_t>(t.tail(h))] = 1;
    if (t.twin[static_cast<size_t>(h)] == kInvalid) {
      bdry[static_cast<size_t>(t.tail(h))] = 1;
      bdry[static_cast<size_t>(t.head(h))] = 1;
    }
  }
  for (Index v = 0; v < t.num_vertices; ++v) {
    const auto sv = static_cast<size_t>(v);
    if (ref[sv] != t.vertex_referenced[sv])
      return broken("vertex_referenced wrong at v=" + to_string(v));
    if (bdry[sv] != t.vertex_on_boundary[sv])
      return broken("vertex_on_boundary wrong at v=" + to_string(v));
    const Index h = t.vertex_halfedge[sv];
    if ((h == kInvalid) != (ref[sv] == 0))
      return broken("vertex_halfedge presence wrong at v=" + to_string(v));
    if (h == kInvalid) continue;
    if (t.tail(h) != v) return broken("vertex_halfedge does not leave v=" + to_string(v));
    if (bdry[sv] != 0 && t.twin[static_cast<size_t>(h)] != kInvalid) {
      return broken("boundary vertex_halfedge is not a boundary halfedge at v=" + to_string(v));
    }
  }
  return ok();
}

Status check_loops_and_components(const Topology& t) {
  std::vector<int> on_loop(static_cast<size_t>(t.num_halfedges()), 0);
  for (const auto& loop : t.boundary_loops) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const Index h = loop[i];
      const Index g = loop[(i + 1) % loop.size()];
      if (t.twin[static_cast<size_t>(h)] != kInvalid)
        return broken("loop contains interior halfedge");
      if (t.head(h) != t.tail(g)) return broken("loop not a chain at h=" + to_string(h));
      ++on_loop[static_cast<size_t>(h)];
    }
  }
  for (Index h = 0; h < t.num_halfedges(); ++h) {
    const int want = t.twin[static_cast<size_t>(h)] == kInvalid ? 1 : 0;
    if (on_loop[static_cast<size_t>(h)] != want)
      return broken("boundary halfedge not on exactly one loop");
    const Index o = t.twin[static_cast<size_t>(h)];
    if (o != kInvalid && t.face_component[static_cast<size_t>(h / 3)] !=
                             t.face_component[static_cast<size_t>(o / 3)]) {
      return broken("adjacent faces in different components at h=" + to_string(h));
    }
  }
  Index chi = 0;
  for (Index c = 0; c < t.num_components; ++c) {
    const auto sc = static_cast<size_t>(c);
    if (2 - t.component_euler[sc] - t.component_boundary_loops[sc] != 2 * t.component_genus[sc]) {
      return broken("genus formula fails for component " + to_string(c));
    }
    chi += t.component_euler[sc];
  }
  Index nv = 0;
  for (uint8_t r : t.vertex_referenced) nv += r;
  if (chi != nv - t.num_edges + t.num_faces) return broken("sum of component chi != V - E + F");
  return ok();
}

}  // namespace

Status check_topology_invariants(const Topology& topo) {
  if (auto s = check_sizes(topo); !s) return s;
  if (auto s = check_halfedges(topo); !s) return s;
  if (auto s = check_vertices(topo); !s) return s;
  return check_loops_and_components(topo);
}

}  // namespace bdflat::mesh
