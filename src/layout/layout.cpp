// Triangle-by-triangle development of a flat metric [CLW16 §4.1, §7.2]. Each new vertex
// is placed left of the directed edge a→b it shares with a placed face (faces are ccw),
// at distance sqrt(ℓ²_a) from a and sqrt(ℓ²_b) from b (law of cosines; the height comes
// from the fma-accurate area of metric::triangle_area, so slivers keep their digits).
#include "layout/layout.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <queue>
#include <string>
#include <tuple>

#include "metric/angles.h"

namespace bdflat::layout {

using mesh::Index;
using mesh::kInvalid;
using mesh::Vec2;

Status Settings::validate() const {
  if (!(component_gap_rel >= 0.0) || !std::isfinite(component_gap_rel)) {
    return make_error(ErrorCode::kInvalidArgument, "layout.component_gap_rel must be >= 0");
  }
  if (!(tol_length_rel > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "layout.tol_length_rel must be > 0");
  }
  if (!(tol_angle_abs > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "layout.tol_angle_abs must be > 0");
  }
  return ok();
}

const char* to_string(LayoutStatus s) noexcept {
  switch (s) {
    case LayoutStatus::kValid:
      return "valid";
    case LayoutStatus::kInvalidMetric:
      return "invalid_metric";
    case LayoutStatus::kFlipped:
      return "flipped";
    case LayoutStatus::kLengthMismatch:
      return "length_mismatch";
    case LayoutStatus::kNotFlat:
      return "not_flat";
  }
  return "unknown";
}

namespace detail {

Status check_layout_inputs(const mesh::Topology& topo,
                           const CutMesh& cm,
                           const std::vector<double>& ell_sq) {
  if (Status s = check_topology_arrays(topo); !s) return s;
  const auto nf = static_cast<size_t>(topo.num_faces);
  if (cm.face_cut_vertices.size() != nf || cm.edge_is_cut.size() != ell_sq.size() ||
      cm.cut_vertex_vertex.size() != static_cast<size_t>(cm.num_cut_vertices)) {
    return make_error(ErrorCode::kInvalidMesh, "layout: cut mesh sizes do not match the topology");
  }
  for (size_t f = 0; f < nf; ++f) {
    for (size_t k = 0; k < 3; ++k) {
      const Index c = cm.face_cut_vertices[f][k];
      if (c < 0 || c >= cm.num_cut_vertices ||
          cm.cut_vertex_vertex[static_cast<size_t>(c)] != topo.faces[f][k]) {
        return make_error(ErrorCode::kInvalidMesh, "layout: cut vertex of face " +
                                                       std::to_string(f) + " corner " +
                                                       std::to_string(k) + " is inconsistent");
      }
    }
  }
  if (ell_sq.size() != static_cast<size_t>(topo.num_edges)) {
    return make_error(ErrorCode::kInvalidArgument, "layout: ell_sq has " +
                                                       std::to_string(ell_sq.size()) +
                                                       " entries, expected one per edge (" +
                                                       std::to_string(topo.num_edges) + ")");
  }
  for (size_t e = 0; e < ell_sq.size(); ++e) {
    if (!std::isfinite(ell_sq[e]) || !(ell_sq[e] > 0.0)) {
      return make_error(ErrorCode::kInvalidArgument,
                        "layout: squared length of edge " + std::to_string(e) + " is " +
                            std::to_string(ell_sq[e]) + " (must be finite and > 0)");
    }
  }
  return ok();
}

}  // namespace detail

namespace {

// The point left of a→b at squared distances la from a and lb from b:
//   x = (d² + la − lb) / (2d) along (b − a)/d,  y = 2·Area(d², la, lb)/d along its left normal.
// For lengths violating the triangle inequality the area is 0 (point on the line).
Vec2 place_third(const Vec2& a, const Vec2& b, double la, double lb) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double d2 = dx * dx + dy * dy;
  const double d = std::sqrt(d2);
  const double x = (d2 + la - lb) / (2.0 * d);
  const double y = 2.0 * metric::triangle_area({d2, la, lb}) / d;
  const double ux = dx / d, uy = dy / d;
  return {a[0] + x * ux - y * uy, a[1] + x * uy + y * ux};
}

double edge_sq(const mesh::Topology& topo, const std::vector<double>& ell_sq, Index f, Index k) {
  return ell_sq[static_cast<size_t>(
      topo.face_edges[static_cast<size_t>(f)][static_cast<size_t>(k)])];
}

// Develops the component of `root` by BFS over uncut interior edges; marks its faces.
// Why BFS: for a metric that is flat only up to rounding (angle defects ~1e-11 at uncut
// vertices), the closure error at an edge where two branches of the tree meet grows with
// the defects enclosed between the branches; the shallow BFS tree keeps that smallest. A
// Dijkstra order on a local conditioning bound was tried and was 10-1000x worse on
// penner-closed-myles meshes with their seamless metrics.
Status develop_component(const mesh::Topology& topo,
                         const CutMesh& cm,
                         const std::vector<double>& ell_sq,
                         Index root,
                         std::vector<uint8_t>& done,
                         std::vector<uint8_t>& placed,
                         std::vector<Vec2>& uvs) {
  auto cv = [&](Index f, Index k) {
    return static_cast<size_t>(
        cm.face_cut_vertices[static_cast<size_t>(f)][static_cast<size_t>(k % 3)]);
  };
  // Root: corner 0 at the origin, corner 1 at (sqrt ℓ²_2, 0), corner 2 ccw (above).
  uvs[cv(root, 0)] = {0.0, 0.0};
  uvs[cv(root, 1)] = {std::sqrt(edge_sq(topo, ell_sq, root, 2)), 0.0};
  uvs[cv(root, 2)] = place_third(uvs[cv(root, 0)], uvs[cv(root, 1)], edge_sq(topo, ell_sq, root, 1),
                                 edge_sq(topo, ell_sq, root, 0));
  for (int k = 0; k < 3; ++k) placed[cv(root, k)] = 1;
  done[static_cast<size_t>(root)] = 1;
  std::deque<Index> queue{root};
  while (!queue.empty()) {
    const Index f = queue.front();
    queue.pop_front();
    for (Index h = 3 * f; h < 3 * f + 3; ++h) {
      const Index t = topo.twin[static_cast<size_t>(h)];
      if (t == kInvalid ||
          cm.edge_is_cut[static_cast<size_t>(topo.halfedge_edge[static_cast<size_t>(h)])] != 0)
        continue;
      const Index g = mesh::halfedge_face(t), k = mesh::halfedge_corner(t);
      if (done[static_cast<size_t>(g)] != 0) continue;
      // t runs from corner k+1 (a) to corner k+2 (b) of g; corner k lies left of a→b.
      const size_t a = cv(g, k + 1), b = cv(g, k + 2), c = cv(g, k);
      if (placed[a] == 0 || placed[b] == 0) {
        return make_error(ErrorCode::kInternal,
                          "layout: face " + std::to_string(g) + " shares an uncut edge with face " +
                              std::to_string(f) + " but not its cut vertices");
      }
      if (placed[c] == 0) {
        uvs[c] = place_third(uvs[a], uvs[b], edge_sq(topo, ell_sq, g, (k + 2) % 3),
                             edge_sq(topo, ell_sq, g, (k + 1) % 3));
        placed[c] = 1;
      }
      done[static_cast<size_t>(g)] = 1;
      queue.push_back(g);
    }
  }
  return ok();
}

// Translates component c so its box starts at (x_c, 0), x_c = Σ_{c' < c} (width_c' + gap).
void arrange_in_row(const mesh::Topology& topo,
                    const CutMesh& cm,
                    double gap_rel,
                    std::vector<Vec2>& uvs) {
  const auto nc = static_cast<size_t>(topo.num_components);
  std::vector<Index> comp(uvs.size(), kInvalid);
  for (size_t f = 0; f < cm.face_cut_vertices.size(); ++f) {
    for (Index c : cm.face_cut_vertices[f]) comp[static_cast<size_t>(c)] = topo.face_component[f];
  }
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::array<double, 4>> box(nc, {inf, inf, -inf, -inf});
  for (size_t i = 0; i < uvs.size(); ++i) {
    if (comp[i] == kInvalid) continue;
    auto& bx = box[static_cast<size_t>(comp[i])];
    bx = {std::min(bx[0], uvs[i][0]), std::min(bx[1], uvs[i][1]), std::max(bx[2], uvs[i][0]),
          std::max(bx[3], uvs[i][1])};
  }
  double extent = 0.0;
  for (const auto& bx : box) extent = std::max({extent, bx[2] - bx[0], bx[3] - bx[1]});
  std::vector<Vec2> shift(nc);
  double x = 0.0;
  for (size_t c = 0; c < nc; ++c) {
    shift[c] = {x - box[c][0], -box[c][1]};
    x += box[c][2] - box[c][0] + gap_rel * extent;
  }
  for (size_t i = 0; i < uvs.size(); ++i) {
    if (comp[i] == kInvalid) continue;
    uvs[i][0] += shift[static_cast<size_t>(comp[i])][0];
    uvs[i][1] += shift[static_cast<size_t>(comp[i])][1];
  }
}

}  // namespace

Expected<Layout> layout_from_lengths(const mesh::Topology& topo,
                                     const CutMesh& cut_mesh,
                                     const std::vector<double>& ell_sq,
                                     const Settings& settings) {
  if (Status s = settings.validate(); !s) return s.error();
  if (Status s = detail::check_layout_inputs(topo, cut_mesh, ell_sq); !s) return s.error();
  Layout out;
  out.uvs.assign(static_cast<size_t>(cut_mesh.num_cut_vertices), {0.0, 0.0});
  std::vector<uint8_t> placed(out.uvs.size(), 0);
  std::vector<uint8_t> done(static_cast<size_t>(topo.num_faces), 0);
  std::vector<uint8_t> comp_seen(static_cast<size_t>(topo.num_components), 0);
  for (Index f = 0; f < topo.num_faces; ++f) {
    if (done[static_cast<size_t>(f)] != 0) continue;
    auto& seen = comp_seen[static_cast<size_t>(topo.face_component[static_cast<size_t>(f)])];
    if (seen != 0) {
      return make_error(ErrorCode::kInvalidArgument,
                        "layout: the cut separates component " +
                            std::to_string(topo.face_component[static_cast<size_t>(f)]) +
                            ": face " + std::to_string(f) + " is not reachable across uncut edges");
    }
    seen = 1;
    if (Status s = develop_component(topo, cut_mesh, ell_sq, f, done, placed, out.uvs); !s) {
      return s.error();
    }
  }
  arrange_in_row(topo, cut_mesh, settings.component_gap_rel, out.uvs);
  Expected<LayoutReport> report = check_layout(topo, cut_mesh, ell_sq, out.uvs, settings);
  if (!report) return report.error();
  out.report = std::move(report).value();
  return out;
}

}  // namespace bdflat::layout
