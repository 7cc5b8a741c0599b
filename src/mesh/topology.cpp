// build_topology(): checks in order (cheap, local first): empty mesh, per-face index
// range / repeated vertex, NaN/Inf coordinates, zero-area faces, duplicate triangles,
// non-manifold edges, inconsistent orientation (also catches non-orientable surfaces),
// non-manifold vertices. Then edges, vertex halfedges, components (BFS over faces),
// boundary loops and per-component Euler characteristic / genus.
#include "mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace bdflat::mesh {
namespace {

using std::to_string;

Error invalid(std::string message) {
  return make_error(ErrorCode::kInvalidMesh, std::move(message));
}

std::string face_str(const Mesh& mesh, Index f) {
  const Tri& t = mesh.faces[static_cast<size_t>(f)];
  return "face " + to_string(f) + " (vertices " + to_string(t[0]) + ", " + to_string(t[1]) + ", " +
         to_string(t[2]) + ")";
}

Status check_faces(const Mesh& mesh, TopologyIssue* issue) {
  if (mesh.faces.empty()) {
    return invalid("empty mesh: no faces (" + to_string(mesh.num_vertices()) + " vertices)");
  }
  const Index nv = mesh.num_vertices();
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Tri& t = mesh.faces[static_cast<size_t>(f)];
    for (Index v : t) {
      if (v < 0 || v >= nv) {
        issue->face = f;
        return invalid(face_str(mesh, f) + ": vertex index " + to_string(v) + " out of range [0, " +
                       to_string(nv) + ")");
      }
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      const Index rep = (t[0] == t[1] || t[0] == t[2]) ? t[0] : t[1];
      issue->face = f;
      return invalid(face_str(mesh, f) + " repeats vertex " + to_string(rep));
    }
  }
  return ok();
}

Status check_geometry(const Mesh& mesh,
                      const std::vector<uint8_t>& referenced,
                      double rel_tol,
                      TopologyIssue* issue) {
  Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL};
  Vec3 hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const Vec3& p = mesh.positions[static_cast<size_t>(v)];
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(p[static_cast<size_t>(i)])) {
        issue->vertex = v;
        return invalid("vertex " + to_string(v) + " has a non-finite coordinate (NaN or Inf)");
      }
    }
    if (referenced[static_cast<size_t>(v)] == 0) continue;
    for (size_t i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  const double diag_sq = (hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]);
  // The method works in squared lengths and their squares (triangle_metric.h): a mesh whose
  // size is far from 1 overflows or underflows double precision there (measured: fine from
  // 1e-75 to 1e77, wrong beyond), long before its coordinates do.
  if (mesh.num_faces() > 0 && !(diag_sq >= 1e-140 && diag_sq <= 1e140)) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "the bounding box diagonal is %.3g: outside the sizes bdflat computes with "
                  "(1e-70 to 1e70); scale the mesh (the map is the same up to that scale)",
                  std::sqrt(diag_sq));
    return invalid(buf);
  }
  const double min_area = rel_tol * diag_sq;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Tri& t = mesh.faces[static_cast<size_t>(f)];
    const Vec3& a = mesh.positions[static_cast<size_t>(t[0])];
    const Vec3& b = mesh.positions[static_cast<size_t>(t[1])];
    const Vec3& c = mesh.positions[static_cast<size_t>(t[2])];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const Vec3 w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    // area = |u x w| / 2
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double area = 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(area >= min_area) || area == 0.0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, " has zero area (%.3g < %.1e * bbox diagonal^2 = %.3g)", area,
                    rel_tol, min_area);
      issue->face = f;
      return invalid(face_str(mesh, f) + buf);
    }
  }
  return ok();
}

Status check_duplicate_faces(const Mesh& mesh, TopologyIssue* issue) {
  std::vector<std::pair<Tri, Index>> sorted(mesh.faces.size());
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    Tri t = mesh.faces[static_cast<size_t>(f)];
    std::sort(t.begin(), t.end());
    sorted[static_cast<size_t>(f)] = {t, f};
  }
  std::sort(sorted.begin(), sorted.end());
  for (size_t i = 1; i < sorted.size(); ++i) {
    if (sorted[i].first == sorted[i - 1].first) {
      issue->face = std::max(sorted[i - 1].second, sorted[i].second);
      return invalid("duplicate triangle: " + face_str(mesh, sorted[i - 1].second) + " and " +
                     face_str(mesh, sorted[i].second) + " use the same three vertices");
    }
  }
  return ok();
}

uint64_t edge_key(Index a, Index b) {
  const auto lo = static_cast<uint64_t>(std::min(a, b));
  const auto hi = static_cast<uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

// Pairs halfedges into twins and numbers the edges in order of first appearance.
Status build_edges(const Mesh& mesh, Topology& topo, TopologyIssue* issue) {
  const Index nh = topo.num_halfedges();
  std::vector<std::pair<uint64_t, Index>> keys(static_cast<size_t>(nh));
  for (Index h = 0; h < nh; ++h)
    keys[static_cast<size_t>(h)] = {edge_key(topo.tail(h), topo.head(h)), h};
  std::sort(keys.begin(), keys.end());
  topo.twin.assign(static_cast<size_t>(nh), kInvalid);
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    while (j < keys.size() && keys[j].first == keys[i].first) ++j;
    const Index h0 = keys[i].second;
    const Index u = std::min(topo.tail(h0), topo.head(h0));
    const Index w = std::max(topo.tail(h0), topo.head(h0));
    auto edge = [u, w] { return "edge (" + to_string(u) + ", " + to_string(w) + ")"; };
    if (j - i > 2) {
      std::string faces;
      for (size_t k = i; k < j; ++k)
        faces += (k > i ? ", " : "") + to_string(halfedge_face(keys[k].second));
      issue->face = halfedge_face(keys[j - 1].second);
      return invalid("non-manifold " + edge() + ": shared by " + to_string(j - i) + " faces (" +
                     faces + ")");
    }
    if (j - i == 2) {
      const Index h1 = keys[i + 1].second;
      if (topo.tail(h0) == topo.tail(h1)) {
        issue->face = std::max(halfedge_face(h0), halfedge_face(h1));
        return invalid("inconsistent orientation: " + edge() +
                       " is traversed in the same direction (" + to_string(topo.tail(h0)) + " -> " +
                       to_string(topo.head(h0)) + ") by " + face_str(mesh, halfedge_face(h0)) +
                       " and " + face_str(mesh, halfedge_face(h1)) +
                       " (a flipped face, or a non-orientable surface such as a Moebius band)");
      }
      topo.twin[static_cast<size_t>(h0)] = h1;
      topo.twin[static_cast<size_t>(h1)] = h0;
    }
    i = j;
  }
  topo.halfedge_edge.assign(static_cast<size_t>(nh), kInvalid);
  for (Index h = 0; h < nh; ++h) {
    if (topo.halfedge_edge[static_cast<size_t>(h)] != kInvalid) continue;
    const Index e = topo.num_edges++;
    const Index t = topo.twin[static_cast<size_t>(h)];
    topo.halfedge_edge[static_cast<size_t>(h)] = e;
    if (t != kInvalid) topo.halfedge_edge[static_cast<size_t>(t)] = e;
    const Index a = topo.tail(h);
    const Index b = topo.head(h);
    topo.edge_vertices.push_back({std::min(a, b), std::max(a, b)});
    topo.edge_halfedges.push_back({h, t});  // h < t: h is seen first
  }
  topo.face_edges.resize(static_cast<size_t>(topo.num_faces));
  for (Index h = 0; h < nh; ++h) {
    topo.face_edges[static_cast<size_t>(h / 3)][static_cast<size_t>(h % 3)] =
        topo.halfedge_edge[static_cast<size_t>(h)];
  }
  return ok();
}

// Chooses vertex_halfedge (the boundary halfedge leaving v, else the smallest outgoing
// one), then checks that the ccw walk from it visits every incident face: one fan.
Status build_vertex_fans(Topology& topo, TopologyIssue* issue) {
  const auto nv = static_cast<size_t>(topo.num_vertices);
  std::vector<Index> degree(nv, 0);
  topo.vertex_halfedge.assign(nv, kInvalid);
  topo.vertex_on_boundary.assign(nv, 0);
  for (Index h = 0; h < topo.num_halfedges(); ++h) {
    const auto v = static_cast<size_t>(topo.tail(h));
    ++degree[v];
    const bool bdry = topo.is_boundary_halfedge(h);
    if (topo.vertex_halfedge[v] == kInvalid || (bdry && topo.vertex_on_boundary[v] == 0)) {
      topo.vertex_halfedge[v] = h;
    }
    if (bdry) topo.vertex_on_boundary[v] = 1;
  }
  for (size_t v = 0; v < nv; ++v) {
    const Index start = topo.vertex_halfedge[v];
    if (start == kInvalid) continue;
    Index count = 0;
    Index h = start;
    do {
      ++count;
      h = ccw_outgoing(topo, h);
    } while (h != kInvalid && h != start && count <= degree[v]);
    if (count != degree[v]) {
      issue->vertex = static_cast<Index>(v);
      return invalid("non-manifold vertex " + to_string(v) + ": its " + to_string(degree[v]) +
                     " faces form more than one fan (walking around it reaches only " +
                     to_string(count) + "; e.g. a bowtie)");
    }
  }
  return ok();
}

void build_components(Topology& topo) {
  const auto nf = static_cast<size_t>(topo.num_faces);
  topo.face_component.assign(nf, kInvalid);
  std::vector<Index> queue;
  queue.reserve(nf);
  for (size_t seed = 0; seed < nf; ++seed) {
    if (topo.face_component[seed] != kInvalid) continue;
    const Index c = topo.num_components++;
    queue.clear();
    queue.push_back(static_cast<Index>(seed));
    topo.face_component[seed] = c;
    for (size_t q = 0; q < queue.size(); ++q) {
      for (Index k = 0; k < 3; ++k) {
        const Index t = topo.twin[static_cast<size_t>(3 * queue[q] + k)];
        if (t == kInvalid) continue;
        const auto g = static_cast<size_t>(halfedge_face(t));
        if (topo.face_component[g] == kInvalid) {
          topo.face_component[g] = c;
          queue.push_back(static_cast<Index>(g));
        }
      }
    }
  }
}

// Boundary loops follow the face orientation: the boundary halfedge after h is the
// boundary halfedge leaving head(h), which is vertex_halfedge[head(h)].
void build_boundary_loops(Topology& topo) {
  std::vector<uint8_t> seen(static_cast<size_t>(topo.num_halfedges()), 0);
  for (Index h0 = 0; h0 < topo.num_halfedges(); ++h0) {
    if (!topo.is_boundary_halfedge(h0) || seen[static_cast<size_t>(h0)] != 0) continue;
    std::vector<Index> loop;
    for (Index h = h0; seen[static_cast<size_t>(h)] == 0;
         h = topo.vertex_halfedge[static_cast<size_t>(topo.head(h))]) {
      seen[static_cast<size_t>(h)] = 1;
      loop.push_back(h);
    }
    topo.boundary_loops.push_back(std::move(loop));
  }
}

// chi_c = V_c - E_c + F_c; genus_c = (2 - chi_c - loops_c) / 2 (closed orientable + holes).
void build_component_stats(Topology& topo) {
  const auto nc = static_cast<size_t>(topo.num_components);
  std::vector<Index> nv(nc, 0), ne(nc, 0), nf(nc, 0);
  topo.component_boundary_loops.assign(nc, 0);
  for (Index c : topo.face_component) ++nf[static_cast<size_t>(c)];
  for (const auto& eh : topo.edge_halfedges)
    ++ne[static_cast<size_t>(topo.face_component[static_cast<size_t>(halfedge_face(eh[0]))])];
  for (Index h : topo.vertex_halfedge) {
    if (h != kInvalid)
      ++nv[static_cast<size_t>(topo.face_component[static_cast<size_t>(halfedge_face(h))])];
  }
  for (const auto& loop : topo.boundary_loops) {
    ++topo.component_boundary_loops[static_cast<size_t>(
        topo.face_component[static_cast<size_t>(halfedge_face(loop[0]))])];
  }
  topo.component_euler.resize(nc);
  topo.component_genus.resize(nc);
  for (size_t c = 0; c < nc; ++c) {
    topo.component_euler[c] = nv[c] - ne[c] + nf[c];
    topo.component_genus[c] = (2 - topo.component_euler[c] - topo.component_boundary_loops[c]) / 2;
  }
}

void report_unreferenced(const Topology& topo, std::vector<std::string>* warnings) {
  std::vector<Index> unref;
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (topo.vertex_referenced[static_cast<size_t>(v)] == 0) unref.push_back(v);
  }
  if (unref.empty() || warnings == nullptr) return;
  std::string msg =
      to_string(unref.size()) + " unreferenced vertices (kept in index space, ignored):";
  for (size_t i = 0; i < unref.size() && i < 8; ++i) {
    msg += ' ';
    msg += to_string(unref[i]);
  }
  if (unref.size() > 8) msg += " ...";
  warnings->push_back(std::move(msg));
}

}  // namespace

Status TopologyOptions::validate() const {
  if (!(relative_area_tolerance >= 0.0) || !std::isfinite(relative_area_tolerance)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "relative_area_tolerance must be finite and >= 0");
  }
  return ok();
}

Expected<Topology> build_topology(const Mesh& mesh,
                                  const TopologyOptions& options,
                                  std::vector<std::string>* warnings,
                                  TopologyIssue* issue) {
  TopologyIssue local;
  if (issue == nullptr) issue = &local;
  *issue = TopologyIssue{};
  if (auto s = options.validate(); !s) return s.error();
  if (auto s = check_faces(mesh, issue); !s) return s.error();
  Topology topo;
  topo.num_vertices = mesh.num_vertices();
  topo.num_faces = mesh.num_faces();
  topo.faces = mesh.faces;
  topo.vertex_referenced.assign(static_cast<size_t>(topo.num_vertices), 0);
  for (const Tri& t : mesh.faces) {
    for (Index v : t) topo.vertex_referenced[static_cast<size_t>(v)] = 1;
  }
  if (options.check_geometry) {
    if (auto s =
            check_geometry(mesh, topo.vertex_referenced, options.relative_area_tolerance, issue);
        !s) {
      return s.error();
    }
  }
  if (auto s = check_duplicate_faces(mesh, issue); !s) return s.error();
  if (auto s = build_edges(mesh, topo, issue); !s) return s.error();
  if (auto s = build_vertex_fans(topo, issue); !s) return s.error();
  build_components(topo);
  build_boundary_loops(topo);
  build_component_stats(topo);
  report_unreferenced(topo, warnings);
  return topo;
}

Expected<Topology> build_topology(const Mesh& mesh, std::vector<std::string>* warnings) {
  return build_topology(mesh, TopologyOptions{}, warnings);
}

Index Topology::euler_characteristic() const {
  Index chi = 0;
  for (Index c : component_euler) chi += c;
  return chi;
}

Index Topology::genus() const {
  Index g = 0;
  for (Index c : component_genus) g += c;
  return g;
}

}  // namespace bdflat::mesh
