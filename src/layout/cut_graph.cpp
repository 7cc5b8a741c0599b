// Tree–cotree cut graph [CLW16 §4.1; Eppstein 2003; Erickson–Whittlesey 2005].
// Why primal tree first: with T a BFS (shortest hop path) tree, the cone connections that
// survive pruning are tree paths, i.e. short seams; a dual-first tree leaves the seams
// where BFS fronts meet, which meander. Both give a disk (the complement of any dual
// spanning tree does); T only has to leave the dual graph connected, which holds because
// T with every boundary loop contracted to one node is a tree.
#include "layout/cut_graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <string>

namespace bdflat::layout {

using mesh::kInvalid;

Status CutSettings::validate() const { return ok(); }

namespace {

template <class T>
T& at(std::vector<T>& v, Index i) {
  return v[static_cast<size_t>(i)];
}
template <class T>
const T& at(const std::vector<T>& v, Index i) {
  return v[static_cast<size_t>(i)];
}

struct Adjacency {  // CSR: neighbours of v are nbr[off[v] .. off[v+1]), by edge index
  std::vector<Index> off, nbr, edge;
};

Adjacency vertex_adjacency(const mesh::Topology& topo) {
  Adjacency a;
  a.off.assign(static_cast<size_t>(topo.num_vertices) + 1, 0);
  for (const auto& ev : topo.edge_vertices) {
    ++at(a.off, ev[0] + 1);
    ++at(a.off, ev[1] + 1);
  }
  for (size_t v = 0; v + 1 < a.off.size(); ++v) a.off[v + 1] += a.off[v];
  std::vector<Index> fill(a.off.begin(), a.off.end() - 1);
  a.nbr.resize(static_cast<size_t>(a.off.back()));
  a.edge.resize(a.nbr.size());
  for (Index e = 0; e < topo.num_edges; ++e) {
    const auto& ev = at(topo.edge_vertices, e);
    for (int s = 0; s < 2; ++s) {
      const Index p = at(fill, ev[static_cast<size_t>(s)])++;
      at(a.nbr, p) = ev[static_cast<size_t>(1 - s)];
      at(a.edge, p) = e;
    }
  }
  return a;
}

bool is_interior(const mesh::Topology& topo, Index e) {
  return at(topo.edge_halfedges, e)[1] != kInvalid;
}
Index edge_component(const mesh::Topology& topo, Index e) {
  return at(topo.face_component, mesh::halfedge_face(at(topo.edge_halfedges, e)[0]));
}

// Per component the BFS sources of T: all vertices of its first boundary loop, else its
// first cone, else its smallest vertex. Also fills vertex_loop (loop id or kInvalid).
std::vector<std::vector<Index>> bfs_sources(const mesh::Topology& topo,
                                            const std::vector<uint8_t>& is_cone,
                                            std::vector<Index>& vertex_loop,
                                            std::vector<Index>& root) {
  const auto nc = static_cast<size_t>(topo.num_components);
  std::vector<std::vector<Index>> src(nc);
  vertex_loop.assign(static_cast<size_t>(topo.num_vertices), kInvalid);
  for (Index l = 0; l < static_cast<Index>(topo.boundary_loops.size()); ++l) {
    const auto& loop = at(topo.boundary_loops, l);
    auto& s = at(src, at(topo.face_component, mesh::halfedge_face(loop[0])));
    for (Index h : loop) {
      at(vertex_loop, topo.tail(h)) = l;
      if (s.empty() || at(vertex_loop, s.front()) == l) s.push_back(topo.tail(h));
    }
  }
  std::vector<Index> min_v(nc, kInvalid), min_cone(nc, kInvalid);
  for (Index f = 0; f < topo.num_faces; ++f) {
    const Index c = at(topo.face_component, f);
    for (Index v : at(topo.faces, f)) {
      if (at(min_v, c) == kInvalid || v < at(min_v, c)) at(min_v, c) = v;
      if (at(is_cone, v) != 0 && (at(min_cone, c) == kInvalid || v < at(min_cone, c)))
        at(min_cone, c) = v;
    }
  }
  root.assign(nc, kInvalid);
  for (size_t c = 0; c < nc; ++c) {
    if (src[c].empty()) src[c].push_back(min_cone[c] != kInvalid ? min_cone[c] : min_v[c]);
    root[c] = src[c].front();
  }
  return src;
}

// Primal BFS tree over interior edges; reaching a boundary loop visits all of its vertices
// at once (the loop is contracted), so every loop is entered by exactly one tree edge.
std::vector<uint8_t> primal_tree(const mesh::Topology& topo,
                                 const Adjacency& adj,
                                 const std::vector<std::vector<Index>>& sources,
                                 const std::vector<Index>& vertex_loop) {
  std::vector<uint8_t> in_tree(static_cast<size_t>(topo.num_edges), 0);
  std::vector<uint8_t> seen(static_cast<size_t>(topo.num_vertices), 0);
  std::deque<Index> queue;
  auto visit = [&](Index v) {
    at(seen, v) = 1;
    queue.push_back(v);
  };
  for (const auto& src : sources) {
    for (Index v : src) visit(v);
    while (!queue.empty()) {
      const Index u = queue.front();
      queue.pop_front();
      for (Index p = at(adj.off, u); p < at(adj.off, u + 1); ++p) {
        const Index w = at(adj.nbr, p);
        if (at(seen, w) != 0 || !is_interior(topo, at(adj.edge, p))) continue;
        at(in_tree, at(adj.edge, p)) = 1;
        visit(w);
        if (const Index l = at(vertex_loop, w); l != kInvalid) {
          for (Index h : at(topo.boundary_loops, l)) {
            if (at(seen, topo.tail(h)) == 0) visit(topo.tail(h));
          }
        }
      }
    }
  }
  return in_tree;
}

// Dual BFS spanning tree over the interior edges not in T, from the smallest face of each
// component.
std::vector<uint8_t> dual_tree(const mesh::Topology& topo, const std::vector<uint8_t>& in_tree) {
  std::vector<uint8_t> in_dual(static_cast<size_t>(topo.num_edges), 0);
  std::vector<uint8_t> seen(static_cast<size_t>(topo.num_faces), 0);
  std::deque<Index> queue;
  for (Index root = 0; root < topo.num_faces; ++root) {
    if (at(seen, root) != 0) continue;
    at(seen, root) = 1;
    queue.push_back(root);
    while (!queue.empty()) {
      const Index f = queue.front();
      queue.pop_front();
      for (Index h = 3 * f; h < 3 * f + 3; ++h) {
        const Index t = at(topo.twin, h);
        const Index e = at(topo.halfedge_edge, h);
        if (t == kInvalid || at(in_tree, e) != 0 || at(seen, mesh::halfedge_face(t)) != 0) continue;
        at(in_dual, e) = 1;
        at(seen, mesh::halfedge_face(t)) = 1;
        queue.push_back(mesh::halfedge_face(t));
      }
    }
  }
  return in_dual;
}

// Iteratively removes cut edges whose endpoint has cut degree 1 (boundary edges count in the
// degree) and is not a cone. A closed component keeps at least two cut edges: a cut of one
// edge (a, b) would leave both sides with the same two cut vertices, i.e. no simplicial disk.
void prune(const mesh::Topology& topo,
           const Adjacency& adj,
           const std::vector<uint8_t>& is_cone,
           std::vector<uint8_t>& cut) {
  std::vector<Index> degree(static_cast<size_t>(topo.num_vertices), 0);
  std::vector<Index> comp_cuts(static_cast<size_t>(topo.num_components), 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (at(cut, e) == 0 && is_interior(topo, e)) continue;
    for (Index v : at(topo.edge_vertices, e)) ++at(degree, v);
    if (at(cut, e) != 0) ++at(comp_cuts, edge_component(topo, e));
  }
  std::deque<Index> queue;
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (at(degree, v) == 1 && at(is_cone, v) == 0) queue.push_back(v);
  }
  while (!queue.empty()) {
    const Index v = queue.front();
    queue.pop_front();
    if (at(degree, v) != 1) continue;
    for (Index p = at(adj.off, v); p < at(adj.off, v + 1); ++p) {
      const Index e = at(adj.edge, p);
      if (at(cut, e) == 0) continue;
      const Index c = edge_component(topo, e);
      if (at(comp_cuts, c) == 2 && at(topo.component_boundary_loops, c) == 0) break;
      at(cut, e) = 0;
      --at(comp_cuts, c);
      --at(degree, v);
      const Index w = at(adj.nbr, p);
      if (--at(degree, w) == 1 && at(is_cone, w) == 0) queue.push_back(w);
      break;
    }
  }
}

// A cone of a whole number k >= 2 of turns (θ̂ = 2πk, is_cone == kFullTurnCone) must not be a
// leaf of the cut: the seam across a leaf's cut edge is the rotation by θ̂ about it, here the
// identity, so both sides of the edge land on each other and the cone's angle wraps one point
// k times (not locally injective). For each such leaf v of a closed component: P = a shortest
// path over uncut vertices from v to a cut vertex t beyond v's leaf branch (v ... x, x its
// first anchor = cone or branch vertex); with Q the cut path t -> v, the cycle P ∪ Q loses
// the cut segment from t to the first anchor after t. V − E and connectivity of the cut are
// unchanged, so its complement stays one disk; v gets cut degree 2.
void split_full_turn_leaves(const mesh::Topology& topo,
                            const Adjacency& adj,
                            const std::vector<uint8_t>& is_cone,
                            std::vector<uint8_t>& cut) {
  const auto nv = static_cast<size_t>(topo.num_vertices);
  std::vector<Index> degree(nv, 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (at(cut, e) == 0) continue;
    for (Index v : at(topo.edge_vertices, e)) ++at(degree, v);
  }
  auto anchor = [&](Index w) { return at(is_cone, w) != 0 || at(degree, w) >= 3; };
  auto cut_neighbour = [&](Index w, Index not_this) {
    for (Index p = at(adj.off, w); p < at(adj.off, w + 1); ++p) {
      if (at(cut, at(adj.edge, p)) != 0 && at(adj.nbr, p) != not_this) return at(adj.nbr, p);
    }
    return kInvalid;
  };
  // Path from `from` to the first vertex with stop(w) over edges with use(e), not entering
  // vertices with skip(w); returns the vertices [from, ..., to] and the edges between them.
  auto bfs_path = [&](Index from, auto use, auto skip, auto stop, std::vector<Index>& path,
                      std::vector<Index>& edges) {
    std::vector<Index> par(nv, kInvalid), par_edge(nv, kInvalid);
    std::deque<Index> queue{from};
    at(par, from) = from;
    Index to = kInvalid;
    while (!queue.empty() && to == kInvalid) {
      const Index u = queue.front();
      queue.pop_front();
      for (Index p = at(adj.off, u); p < at(adj.off, u + 1) && to == kInvalid; ++p) {
        const Index w = at(adj.nbr, p), e = at(adj.edge, p);
        if (at(par, w) != kInvalid || !use(e) || skip(w)) continue;
        at(par, w) = u;
        at(par_edge, w) = e;
        if (stop(w))
          to = w;
        else
          queue.push_back(w);
      }
    }
    path.clear();
    edges.clear();
    if (to == kInvalid) return false;
    for (Index w = to; w != from; w = at(par, w)) {
      path.push_back(w);
      edges.push_back(at(par_edge, w));
    }
    path.push_back(from);
    std::reverse(path.begin(), path.end());
    std::reverse(edges.begin(), edges.end());
    return true;
  };
  std::vector<uint8_t> in_branch(nv, 0);
  std::vector<Index> p_path, p_edges, q_path, q_edges;
  for (Index v = 0; v < topo.num_vertices; ++v) {
    const Index h = at(topo.vertex_halfedge, v);
    if (at(is_cone, v) != kFullTurnCone || at(degree, v) != 1 || h == kInvalid ||
        at(topo.component_boundary_loops, at(topo.face_component, mesh::halfedge_face(h))) != 0)
      continue;
    std::vector<Index> branch{v};  // v's leaf branch up to and including its first anchor x
    for (Index prev = v, cur = cut_neighbour(v, kInvalid); cur != kInvalid;) {
      branch.push_back(cur);
      if (anchor(cur)) break;
      const Index nxt = cut_neighbour(cur, prev);
      prev = cur;
      cur = nxt;
    }
    for (Index w : branch) at(in_branch, w) = 1;
    const bool found = bfs_path(
        v, [&](Index e) { return at(cut, e) == 0; }, [&](Index w) { return at(in_branch, w) != 0; },
        [&](Index w) { return at(degree, w) > 0; }, p_path, p_edges);
    for (Index w : branch) at(in_branch, w) = 0;
    if (!found) continue;  // no such path: leave the cut as it is
    const Index t = p_path.back();
    if (!bfs_path(
            t, [&](Index e) { return at(cut, e) != 0; }, [](Index) { return false; },
            [&](Index w) { return w == v; }, q_path, q_edges))
      continue;
    for (size_t i = 0; i < p_edges.size(); ++i) {  // add P
      at(cut, p_edges[i]) = 1;
      ++at(degree, p_path[i]);
      ++at(degree, p_path[i + 1]);
    }
    // Q runs t -> v: drop its segment from t to the first anchor (x at the latest).
    for (size_t i = 0; i < q_edges.size(); ++i) {
      at(cut, q_edges[i]) = 0;
      --at(degree, q_path[i]);
      --at(degree, q_path[i + 1]);
      if (at(is_cone, q_path[i + 1]) != 0 || at(degree, q_path[i + 1]) >= 2) break;
    }
  }
}

}  // namespace

Expected<std::vector<uint8_t>> cone_flags(const mesh::Topology& topo,
                                          const std::vector<double>& theta_hat,
                                          double tol_abs) {
  if (theta_hat.size() != static_cast<size_t>(topo.num_vertices) ||
      topo.vertex_on_boundary.size() != theta_hat.size()) {
    return make_error(ErrorCode::kInvalidArgument,
                      "cone_flags: " + std::to_string(theta_hat.size()) +
                          " target angles, expected one per vertex (" +
                          std::to_string(topo.num_vertices) + ")");
  }
  std::vector<uint8_t> cone(theta_hat.size(), 0);
  for (size_t v = 0; v < cone.size(); ++v) {
    const double th = theta_hat[v];
    cone[v] = topo.vertex_on_boundary[v] == 0 && !std::isnan(th) &&
              !(std::abs(th - 2.0 * std::numbers::pi) <= tol_abs);
    if (cone[v] != 0) cone[v] = full_turn_flag(th, tol_abs);
  }
  return cone;
}

Expected<CutGraph> compute_cut_graph(const mesh::Topology& topo,
                                     const std::vector<uint8_t>& is_cone,
                                     const CutSettings& settings) {
  if (Status s = settings.validate(); !s) return s.error();
  if (Status s = detail::check_topology_arrays(topo); !s) return s.error();
  if (is_cone.size() != static_cast<size_t>(topo.num_vertices)) {
    return make_error(ErrorCode::kInvalidArgument, "compute_cut_graph: is_cone has " +
                                                       std::to_string(is_cone.size()) +
                                                       " entries, expected one per vertex (" +
                                                       std::to_string(topo.num_vertices) + ")");
  }
  CutGraph g;
  const Adjacency adj = vertex_adjacency(topo);
  std::vector<Index> vertex_loop;
  const auto sources = bfs_sources(topo, is_cone, vertex_loop, g.component_root_vertex);
  const std::vector<uint8_t> in_tree = primal_tree(topo, adj, sources, vertex_loop);
  const std::vector<uint8_t> in_dual = dual_tree(topo, in_tree);

  // Cut = interior edges not in D = T ∪ L; L counted per component.
  std::vector<uint8_t> cut(static_cast<size_t>(topo.num_edges), 0);
  g.component_leftover_edges.assign(static_cast<size_t>(topo.num_components), 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (!is_interior(topo, e) || at(in_dual, e) != 0) continue;
    at(cut, e) = 1;
    if (at(in_tree, e) == 0) ++at(g.component_leftover_edges, edge_component(topo, e));
  }
  if (settings.prune_dangling) prune(topo, adj, is_cone, cut);
  split_full_turn_leaves(topo, adj, is_cone, cut);
  for (uint8_t c : cut) g.num_cut_edges += c;

  Expected<CutMesh> cm = build_cut_mesh(topo, cut);
  if (!cm) return cm.error();
  g.cut_mesh = std::move(cm).value();
  return g;
}

}  // namespace bdflat::layout
