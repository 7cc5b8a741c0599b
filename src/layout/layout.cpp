// Triangle-by-triangle development of a flat metric [CLW16 §4.1, §7.2]. Each new vertex
// is placed left of the directed edge a→b it shares with a placed face (faces are ccw),
// along the directions of its sides from a and from b, given by the face's rotation, which
// is propagated across the tree from the corner angles (see develop_component).
#include "layout/layout.h"

#include <algorithm>
#include <array>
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

using Real = long double;  // development arithmetic (x87 80-bit on x86: 3 more digits)
constexpr Real kTwoPi = 6.283185307179586476925286766559L;

double edge_sq(const mesh::Topology& topo, const std::vector<double>& ell_sq, Index f, Index k) {
  return ell_sq[static_cast<size_t>(
      topo.face_edges[static_cast<size_t>(f)][static_cast<size_t>(k)])];
}

// Face f in its own frame: corner 0 at the origin, side 0→1 along +u, ccw. dir[k] is the
// direction angle of side k→k+1: dir = {0, π − α1, π + α0} (α from metric::corner_angles,
// atan2 with the fma-accurate area: slivers keep their digits); len[k] = |side k→k+1|.
struct FaceFrame {
  std::array<Real, 3> dir{};
  std::array<Real, 3> len{};
};

FaceFrame face_frame(const mesh::Topology& topo, const std::vector<double>& ell_sq, Index f) {
  const metric::Sq3 l{edge_sq(topo, ell_sq, f, 0), edge_sq(topo, ell_sq, f, 1),
                      edge_sq(topo, ell_sq, f, 2)};
  const std::array<double, 3> alpha = metric::corner_angles(l);
  const Real pi = kTwoPi / 2;
  FaceFrame fr;
  fr.dir = {0.0L, pi - alpha[1], pi + alpha[0]};
  // Side k→k+1 is opposite corner k+2.
  for (int k = 0; k < 3; ++k)
    fr.len[static_cast<size_t>(k)] =
        std::sqrt(static_cast<Real>(l[static_cast<size_t>((k + 2) % 3)]));
  return fr;
}

struct Point {
  Real u = 0, v = 0;
};

// Develops components by BFS over uncut interior edges (develop(root) marks the faces).
// Each face carries a rotation φ_f (its frame → the plane); across a shared side the global
// directions agree (opposite orientation): φ_g + dir_g(side) = φ_f + dir_f(side) + π. A new
// vertex c is placed from both endpoints a, b of the shared side along the global directions
// of sides a→c and b→c, averaged with weights ∝ 1/|ac|², 1/|bc|² (a rotation error moves
// the estimate from the nearer endpoint less). Why rotations, not positions: developing
// positions across a side of length d to a vertex at distance L multiplies the endpoints'
// errors by ~L/d, and along a chain of needles (penner-closed-myles/block, 0.05° angles) that
// compounded to 1.7e-6 relative length errors (now 2.5e-10); rotation errors only add up.
// Why BFS: for a metric that is flat only up to rounding (angle defects ~1e-11 at uncut
// vertices), the closure error at an edge where two branches of the tree meet grows with
// the defects enclosed between the branches; the shallow BFS tree keeps that smallest. A
// Dijkstra order on a local conditioning bound was tried and was 10-1000x worse on
// penner-closed-myles meshes with their seamless metrics.
struct Developer {
  const mesh::Topology& topo;
  const CutMesh& cm;
  const std::vector<double>& ell_sq;
  std::vector<uint8_t> done;     // per face: developed
  std::vector<uint8_t> placed;   // per cut vertex: has a position
  std::vector<Point> pts;        // per cut vertex
  std::vector<Real> phi;         // per face: rotation φ_f
  std::vector<FaceFrame> frame;  // per face (set when developed)

  Developer(const mesh::Topology& t, const CutMesh& c, const std::vector<double>& l)
      : topo(t),
        cm(c),
        ell_sq(l),
        done(static_cast<size_t>(t.num_faces), 0),
        placed(static_cast<size_t>(c.num_cut_vertices), 0),
        pts(static_cast<size_t>(c.num_cut_vertices)),
        phi(static_cast<size_t>(t.num_faces), 0.0L),
        frame(static_cast<size_t>(t.num_faces)) {}

  size_t cv(Index f, Index k) const {
    return static_cast<size_t>(
        cm.face_cut_vertices[static_cast<size_t>(f)][static_cast<size_t>(k % 3)]);
  }

  // Root: corner 0 at the origin, side 0→1 along +u, corner 2 ccw (above).
  void place_root(Index root) {
    const auto r = static_cast<size_t>(root);
    frame[r] = face_frame(topo, ell_sq, root);
    const FaceFrame& fr = frame[r];
    pts[cv(root, 0)] = {0.0L, 0.0L};
    pts[cv(root, 1)] = {fr.len[0], 0.0L};
    pts[cv(root, 2)] = {fr.len[2] * std::cos(fr.dir[2] - kTwoPi / 2),
                        fr.len[2] * std::sin(fr.dir[2] - kTwoPi / 2)};
    for (int k = 0; k < 3; ++k) placed[cv(root, k)] = 1;
    done[r] = 1;
  }

  // Face g entered from face f across halfedge h (side (kf+1)→(kf+2) of f, kf = h − 3f),
  // whose twin is side (k+1)→(k+2) of g: sets φ_g and places corner k of g if needed.
  void enter(Index f, Index h, Index g, Index k) {
    const auto gs = static_cast<size_t>(g), fs = static_cast<size_t>(f);
    FaceFrame& fg = frame[gs];
    fg = face_frame(topo, ell_sq, g);
    const auto kf = static_cast<size_t>(h - 3 * f), ks = static_cast<size_t>(k);
    phi[gs] = std::remainder(
        phi[fs] + frame[fs].dir[(kf + 1) % 3] + kTwoPi / 2 - fg.dir[(ks + 1) % 3], kTwoPi);
    const size_t a = cv(g, k + 1), b = cv(g, k + 2), c = cv(g, k);
    if (placed[c] == 0) {
      // From a along side a→c (reverse of side k→k+1), from b along side b→c (k+2→k).
      const Real da = phi[gs] + fg.dir[ks] + kTwoPi / 2, db = phi[gs] + fg.dir[(ks + 2) % 3];
      const Real la = fg.len[ks], lb = fg.len[(ks + 2) % 3];
      const Real wa = lb * lb / (la * la + lb * lb), wb = 1.0L - wa;
      pts[c] = {wa * (pts[a].u + la * std::cos(da)) + wb * (pts[b].u + lb * std::cos(db)),
                wa * (pts[a].v + la * std::sin(da)) + wb * (pts[b].v + lb * std::sin(db))};
      placed[c] = 1;
    }
    done[gs] = 1;
  }

  Status develop(Index root) {
    place_root(root);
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
        if (placed[cv(g, k + 1)] == 0 || placed[cv(g, k + 2)] == 0) {
          return make_error(ErrorCode::kInternal, "layout: face " + std::to_string(g) +
                                                      " shares an uncut edge with face " +
                                                      std::to_string(f) +
                                                      " but not its cut vertices");
        }
        enter(f, h, g, k);
        queue.push_back(g);
      }
    }
    return ok();
  }
};

}  // namespace

namespace detail {

namespace {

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

Expected<Layout> finish_layout(const mesh::Topology& topo,
                               const CutMesh& cm,
                               const std::vector<double>& ell_sq,
                               const Settings& settings,
                               std::vector<Vec2> uvs) {
  arrange_in_row(topo, cm, settings.component_gap_rel, uvs);
  Expected<LayoutReport> report = check_layout(topo, cm, ell_sq, uvs, settings);
  if (!report) return report.error();
  return Layout{std::move(uvs), std::move(report).value()};
}

}  // namespace detail

Expected<Layout> layout_from_lengths(const mesh::Topology& topo,
                                     const CutMesh& cut_mesh,
                                     const std::vector<double>& ell_sq,
                                     const Settings& settings) {
  if (Status s = settings.validate(); !s) return s.error();
  if (Status s = detail::check_layout_inputs(topo, cut_mesh, ell_sq); !s) return s.error();
  Layout out;
  Developer dev(topo, cut_mesh, ell_sq);
  std::vector<uint8_t> comp_seen(static_cast<size_t>(topo.num_components), 0);
  for (Index f = 0; f < topo.num_faces; ++f) {
    if (dev.done[static_cast<size_t>(f)] != 0) continue;
    auto& seen = comp_seen[static_cast<size_t>(topo.face_component[static_cast<size_t>(f)])];
    if (seen != 0) {
      return make_error(ErrorCode::kInvalidArgument,
                        "layout: the cut separates component " +
                            std::to_string(topo.face_component[static_cast<size_t>(f)]) +
                            ": face " + std::to_string(f) + " is not reachable across uncut edges");
    }
    seen = 1;
    if (Status s = dev.develop(f); !s) return s.error();
  }
  out.uvs.resize(dev.pts.size());
  for (size_t i = 0; i < dev.pts.size(); ++i) {
    out.uvs[i] = {static_cast<double>(dev.pts[i].u), static_cast<double>(dev.pts[i].v)};
  }
  return detail::finish_layout(topo, cut_mesh, ell_sq, settings, std::move(out.uvs));
}

}  // namespace bdflat::layout
