// Tests of layout/lscm_layout.h: a flat metric is reproduced exactly (every length, no flips);
// on a metric that is not flat (a bumpy disk's 3D lengths, a closed cube with its cones left
// unflattened) the UVs are the minimizer of the LSCM energy, checked by an independent
// complex-arithmetic evaluation of that energy (zero gradient by finite differences, no
// decrease along random directions), without flips on the disk and with far fewer flips and
// smaller length errors than the dual-tree development of the cube's metric.
#include "layout/lscm_layout.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>

#include "layout/cut_graph.h"
#include "layout_meshes.h"
#include "mesh/topology.h"

namespace bdflat::layout {
namespace {

using Cx = std::complex<double>;

struct Case {
  mesh::Topology topo;
  CutGraph cut;
  std::vector<double> ell_sq;
};

// The 3D lengths of m, cut through the first max_cones vertices where they are not flat
// (all of them by default; with 0 only as far as the topology needs: a disk is not cut).
Case make_case(const mesh::Mesh& m, int max_cones = -1) {
  Case c;
  auto t = mesh::build_topology(m);
  REQUIRE(t.has_value());
  c.topo = std::move(t).value();
  c.ell_sq = testing::lengths_3d(c.topo, m);
  std::vector<uint8_t> cone = testing::cones_from_lengths(c.topo, c.ell_sq);
  int kept = 0;
  for (auto& x : cone) {
    if (x != 0 && max_cones >= 0 && ++kept > max_cones) x = 0;
  }
  auto g = compute_cut_graph(c.topo, cone);
  REQUIRE(g.has_value());
  c.cut = std::move(g).value();
  return c;
}

// Σ_f |Σ_j W_fj U_j|² / (2 A_f), W_fj = p_{j+2} − p_{j+1} in the face's own frame from its
// lengths (law of cosines via the angle at corner 0), written independently of the solver.
double lscm_energy(const Case& c, const std::vector<mesh::Vec2>& uv) {
  double e = 0;
  for (size_t f = 0; f < c.topo.face_edges.size(); ++f) {
    double l[3];
    for (size_t k = 0; k < 3; ++k) l[k] = c.ell_sq[static_cast<size_t>(c.topo.face_edges[f][k])];
    const double a = std::sqrt(l[2]), b = std::sqrt(l[1]);
    const double cos0 = (l[1] + l[2] - l[0]) / (2 * a * b);
    const Cx p[3] = {Cx(0, 0), Cx(a, 0), std::polar(b, std::acos(std::clamp(cos0, -1.0, 1.0)))};
    const double area = 0.5 * a * p[2].imag();
    Cx s(0, 0);
    for (size_t j = 0; j < 3; ++j) {
      const auto& q = uv[static_cast<size_t>(c.cut.cut_mesh.face_cut_vertices[f][j])];
      s += (p[(j + 2) % 3] - p[(j + 1) % 3]) * Cx(q[0], q[1]);
    }
    e += std::norm(s) / (2 * area);
  }
  return e;
}

double max_length_error(const Case& c, const Layout& lay) {
  double worst = 0;
  for (size_t f = 0; f < c.topo.face_edges.size(); ++f) {
    const auto& t = c.cut.cut_mesh.face_cut_vertices[f];
    for (size_t k = 0; k < 3; ++k) {
      const auto& a = lay.uvs[static_cast<size_t>(t[(k + 1) % 3])];
      const auto& b = lay.uvs[static_cast<size_t>(t[(k + 2) % 3])];
      const double d = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      const double l = c.ell_sq[static_cast<size_t>(c.topo.face_edges[f][k])];
      worst = std::max(worst, std::abs(d - l) / l);
    }
  }
  return worst;
}

// The minimizer over all UVs except the pinned ones: E does not decrease along random
// directions that keep the pins, and its directional derivative vanishes (central FD).
void check_minimizer(const Case& c, const Layout& lay) {
  const double e0 = lscm_energy(c, lay.uvs);
  // The pins are two corners of each component's first face; moving everything else.
  std::vector<uint8_t> pin(lay.uvs.size(), 0);
  std::vector<uint8_t> comp_done(static_cast<size_t>(c.topo.num_components), 0);
  for (size_t f = 0; f < c.topo.face_edges.size(); ++f) {
    auto& d = comp_done[static_cast<size_t>(c.topo.face_component[f])];
    if (d != 0) continue;
    d = 1;
    pin[static_cast<size_t>(c.cut.cut_mesh.face_cut_vertices[f][0])] = 1;
    pin[static_cast<size_t>(c.cut.cut_mesh.face_cut_vertices[f][1])] = 1;
  }
  std::mt19937 rng(3);
  std::normal_distribution<double> nd;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<mesh::Vec2> dir(lay.uvs.size(), {0.0, 0.0});
    for (size_t i = 0; i < dir.size(); ++i) {
      if (pin[i] == 0) dir[i] = {nd(rng), nd(rng)};
    }
    auto moved = [&](double t) {
      std::vector<mesh::Vec2> u = lay.uvs;
      for (size_t i = 0; i < u.size(); ++i) {
        u[i][0] += t * dir[i][0];
        u[i][1] += t * dir[i][1];
      }
      return lscm_energy(c, u);
    };
    const double h = 1e-4;
    const double ep = moved(h), em = moved(-h);
    const double slope = (ep - em) / (2 * h);
    const double curvature = (ep - 2 * e0 + em) / (h * h);  // > 0: E is a convex quadratic
    CHECK(curvature > 0);
    CHECK(std::abs(slope) <= 1e-6 * std::max(1.0, curvature));
    CHECK(ep >= e0 - 1e-12 * std::max(1.0, e0));
    CHECK(em >= e0 - 1e-12 * std::max(1.0, e0));
  }
}

TEST_CASE("layout.lscm.flat_metric_is_reproduced") {
  const auto fm = testing::planar_grid(8, 6, 0.25);
  const Case c = make_case(fm.mesh);
  auto lay = lscm_layout_from_lengths(c.topo, c.cut.cut_mesh, c.ell_sq);
  REQUIRE_MESSAGE(lay.has_value(), (lay ? "" : lay.error().message));
  CHECK(lay->report.status == LayoutStatus::kValid);
  CHECK(lay->report.num_flipped == 0);
  CHECK(max_length_error(c, *lay) < 1e-9);
  CHECK(lscm_energy(c, lay->uvs) < 1e-18 * 100.0);
}

TEST_CASE("layout.lscm.bumpy_disk_is_the_energy_minimizer_without_flips") {
  auto fm = testing::planar_grid(12, 12, 0.2);
  for (auto& p : fm.mesh.positions) {  // a bump: the 3D lengths are not flat
    const double dx = p[0] - 6, dy = p[1] - 6;
    p[2] = 4.0 * std::exp(-(dx * dx + dy * dy) / 8.0);
  }
  const Case c = make_case(fm.mesh, /*max_cones=*/0);
  auto lay = lscm_layout_from_lengths(c.topo, c.cut.cut_mesh, c.ell_sq);
  REQUIRE(lay.has_value());
  CHECK(lay->report.num_flipped == 0);
  CHECK(lay->report.num_degenerate == 0);
  CHECK(lay->report.status == LayoutStatus::kLengthMismatch);  // honest: the metric is curved
  check_minimizer(c, *lay);
}

TEST_CASE("layout.lscm.closed_cube_without_flattening") {
  // The cube's own 3D metric: flat except at its 8 corners (3π/2 cones). Cutting through
  // only 2 of them leaves 6 curved vertices inside the disk; the development of such a
  // metric folds over itself, LSCM spreads the defect over the faces.
  const Case c = make_case(testing::voxel_surface({{0, 0, 0}}, 6), /*max_cones=*/2);
  auto lay = lscm_layout_from_lengths(c.topo, c.cut.cut_mesh, c.ell_sq);
  REQUIRE(lay.has_value());
  check_minimizer(c, *lay);
  auto dev = layout_from_lengths(c.topo, c.cut.cut_mesh, c.ell_sq);
  REQUIRE(dev.has_value());
  INFO("lscm flips " << lay->report.num_flipped << " err " << lay->report.max_length_error_rel
                     << "; develop flips " << dev->report.num_flipped << " err "
                     << dev->report.max_length_error_rel);
  // Measured (s = 6, 432 faces): LSCM 1 flip (at a corner, where the discrete conformal map
  // of a concentrated 3π/2 cone folds one triangle), max relative error 1.0; the development
  // 12 flips, error 604.
  CHECK(lay->report.num_flipped * 4 <= dev->report.num_flipped);
  CHECK(lay->report.max_length_error_rel * 100 <= dev->report.max_length_error_rel);
}

}  // namespace
}  // namespace bdflat::layout
