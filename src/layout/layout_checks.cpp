// check_layout(): measures a UV layout against the metric it should realize [CLW16 §3.3]:
// signed areas (uv_checks.h), squared lengths on both sides of every seam, and the angle sum
// Σα = 2π at every interior vertex with no incident cut edge (α from the UVs by atan2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "layout/layout.h"
#include "layout/uv_checks.h"
#include "metric/angles.h"

namespace bdflat::layout {

using mesh::Index;
using mesh::kInvalid;
using mesh::Vec2;

namespace {

double dist_sq(const Vec2& p, const Vec2& q) {
  const double dx = p[0] - q[0], dy = p[1] - q[1];
  return dx * dx + dy * dy;
}

// |Δuv|² of the side of edge face_edges[f][k] in face f (corners k+1, k+2).
double side_sq(const CutMesh& cm, const std::vector<Vec2>& uvs, Index h) {
  const auto& t = cm.face_cut_vertices[static_cast<size_t>(mesh::halfedge_face(h))];
  const auto k = static_cast<size_t>(mesh::halfedge_corner(h));
  return dist_sq(uvs[static_cast<size_t>(t[(k + 1) % 3])],
                 uvs[static_cast<size_t>(t[(k + 2) % 3])]);
}

void check_lengths(const mesh::Topology& topo,
                   const CutMesh& cm,
                   const std::vector<double>& ell_sq,
                   const std::vector<Vec2>& uvs,
                   LayoutReport& r) {
  for (Index h = 0; h < topo.num_halfedges(); ++h) {
    const Index e = topo.halfedge_edge[static_cast<size_t>(h)];
    const double l = ell_sq[static_cast<size_t>(e)];
    const double err = std::abs(side_sq(cm, uvs, h) - l) / l;
    if (!(err <= r.max_length_error_rel)) {  // also catches NaN
      r.max_length_error_rel = err;
      r.worst_length_edge = e;
    }
  }
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (cm.edge_is_cut[static_cast<size_t>(e)] == 0) continue;
    const auto& eh = topo.edge_halfedges[static_cast<size_t>(e)];
    const double d = std::abs(side_sq(cm, uvs, eh[0]) - side_sq(cm, uvs, eh[1]));
    r.max_seam_mismatch_rel = std::max(r.max_seam_mismatch_rel, d / ell_sq[static_cast<size_t>(e)]);
  }
}

// Σα at interior vertices without cut edges, α_k = atan2((b−a)×(c−a), (b−a)·(c−a)) at
// corner a of the ccw face (a, b, c); a flipped corner contributes a negative angle.
void check_angle_sums(const mesh::Topology& topo,
                      const CutMesh& cm,
                      const std::vector<Vec2>& uvs,
                      LayoutReport& r) {
  std::vector<uint8_t> uncut(static_cast<size_t>(topo.num_vertices), 1);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (topo.vertex_on_boundary[static_cast<size_t>(v)] != 0) uncut[static_cast<size_t>(v)] = 0;
  }
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (cm.edge_is_cut[static_cast<size_t>(e)] == 0) continue;
    for (Index v : topo.edge_vertices[static_cast<size_t>(e)]) uncut[static_cast<size_t>(v)] = 0;
  }
  std::vector<double> sum(uncut.size(), 0.0);
  std::vector<uint8_t> referenced(uncut.size(), 0);
  for (size_t f = 0; f < cm.face_cut_vertices.size(); ++f) {
    const auto& t = cm.face_cut_vertices[f];
    for (size_t k = 0; k < 3; ++k) {
      const Vec2& a = uvs[static_cast<size_t>(t[k])];
      const Vec2& b = uvs[static_cast<size_t>(t[(k + 1) % 3])];
      const Vec2& c = uvs[static_cast<size_t>(t[(k + 2) % 3])];
      const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
      const auto v = static_cast<size_t>(topo.faces[f][k]);
      sum[v] += std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
      referenced[v] = 1;
    }
  }
  for (size_t v = 0; v < sum.size(); ++v) {
    if (uncut[v] == 0 || referenced[v] == 0) continue;
    const double err = std::abs(sum[v] - 2.0 * std::numbers::pi);
    if (!(err <= r.max_angle_sum_error)) {
      r.max_angle_sum_error = err;
      r.worst_angle_vertex = static_cast<Index>(v);
    }
  }
}

LayoutStatus first_failure(const LayoutReport& r, const Settings& s) {
  if (r.num_invalid_metric_faces > 0) return LayoutStatus::kInvalidMetric;
  if (r.num_flipped + r.num_degenerate > 0) return LayoutStatus::kFlipped;
  if (!(r.max_length_error_rel <= s.tol_length_rel)) return LayoutStatus::kLengthMismatch;
  if (!(r.max_angle_sum_error <= s.tol_angle_abs)) return LayoutStatus::kNotFlat;
  return LayoutStatus::kValid;
}

}  // namespace

Expected<LayoutReport> check_layout(const mesh::Topology& topo,
                                    const CutMesh& cut_mesh,
                                    const std::vector<double>& ell_sq,
                                    const std::vector<Vec2>& uvs,
                                    const Settings& settings) {
  if (Status s = settings.validate(); !s) return s.error();
  if (Status s = detail::check_layout_inputs(topo, cut_mesh, ell_sq); !s) return s.error();
  if (uvs.size() != static_cast<size_t>(cut_mesh.num_cut_vertices)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "check_layout: " + std::to_string(uvs.size()) + " UVs for " +
                          std::to_string(cut_mesh.num_cut_vertices) + " cut vertices");
  }
  Expected<UvAreaStats> areas = uv_face_areas(cut_mesh.face_cut_vertices, uvs);
  if (!areas) return areas.error();
  LayoutReport r;
  r.num_components = topo.num_components;
  r.num_flipped = areas->num_flipped;
  r.num_degenerate = areas->num_zero;
  for (const auto& fe : topo.face_edges) {
    const metric::Sq3 l{ell_sq[static_cast<size_t>(fe[0])], ell_sq[static_cast<size_t>(fe[1])],
                        ell_sq[static_cast<size_t>(fe[2])]};
    if (metric::check_triangle(l) != metric::TriangleCheck::kValid) ++r.num_invalid_metric_faces;
  }
  check_lengths(topo, cut_mesh, ell_sq, uvs, r);
  check_angle_sums(topo, cut_mesh, uvs, r);
  r.status = first_failure(r, settings);
  // The worst edge / vertex only where there is one (no uncut interior vertex: -1).
  const std::string edge =
      r.worst_length_edge >= 0 ? " (edge " + std::to_string(r.worst_length_edge) + ")" : "";
  const std::string vertex =
      r.worst_angle_vertex >= 0 ? " (vertex " + std::to_string(r.worst_angle_vertex) + ")" : "";
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "layout %s: %d components, %d invalid-metric faces, %d flipped, %d degenerate, "
                "max length error %.3e%s, max seam mismatch %.3e, max angle-sum error %.3e%s",
                to_string(r.status), r.num_components, r.num_invalid_metric_faces, r.num_flipped,
                r.num_degenerate, r.max_length_error_rel, edge.c_str(), r.max_seam_mismatch_rel,
                r.max_angle_sum_error, vertex.c_str());
  r.message = buf;
  return r;
}

}  // namespace bdflat::layout
