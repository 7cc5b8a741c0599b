// The SCP loop's local damping (scp/local_damping.h): which edges grow and by how much, checked
// against the faces around the overshooting vertex found independently (a pass over the faces
// and curvature::gaussian_curvature at e*), the fraction rule, the broken-face branch, and the
// weight update's growth, cap and decay.
#include "scp/local_damping.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "curvature/curvature.h"
#include "variants/test_meshes.h"

using namespace bdflat;
using namespace bdflat::scp::detail;

namespace {

struct DampingDisk : testing::BumpyDisk {
  Eigen::VectorXd target;
  std::vector<uint8_t> constrained;
  DampingDisk() : BumpyDisk(0.35, 12) {
    testing::flat_interior_targets(topo, &target, &constrained);
  }
  // Curvature errors |K_v(e0) − 0| of the interior vertices, largest first, with the vertex.
  std::vector<std::pair<double, mesh::Index>> errors() const {
    const Eigen::VectorXd k = curvature::gaussian_curvature(topo, e0);
    std::vector<std::pair<double, mesh::Index>> out;
    for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
      if (constrained[static_cast<size_t>(v)]) out.emplace_back(std::abs(k[v]), v);
    }
    std::sort(out.rbegin(), out.rend());
    return out;
  }
  std::set<mesh::Index> edges_around(mesh::Index v) const {
    std::set<mesh::Index> out;
    for (mesh::Index f = 0; f < topo.num_faces; ++f) {
      const auto& t = topo.faces[static_cast<size_t>(f)];
      if (std::find(t.begin(), t.end(), v) == t.end()) continue;
      for (const mesh::Index e : topo.face_edges[static_cast<size_t>(f)]) out.insert(e);
    }
    return out;
  }
};

}  // namespace

TEST_CASE("scp.local_damping.growth_around_one_overshooting_vertex") {
  const DampingDisk d;
  const auto errs = d.errors();
  REQUIRE(errs.size() == 121);  // 11 x 11 interior vertices: the fraction rule allows 2
  REQUIRE(errs[0].first > errs[1].first);
  // Only the worst vertex is above err_l.
  const double err_l = 0.5 * (errs[0].first + errs[1].first);
  const Eigen::VectorXd g = overshoot_growth(d.topo, d.e0, d.target, d.constrained, err_l);
  const double ratio = errs[0].first / (0.5 * err_l);
  const double expect = std::min(kGrowthCap, ratio * ratio);
  REQUIRE(expect > 1.0);
  const std::set<mesh::Index> around = d.edges_around(errs[0].second);
  CHECK(around.size() >= 9);  // an interior vertex of the grid: 6 faces, 12 edges, or 9 at least
  for (mesh::Index e = 0; e < d.topo.num_edges; ++e) {
    CAPTURE(e);
    CHECK(g[e] == doctest::Approx(around.count(e) ? expect : 0.0).epsilon(1e-12));
  }
}

TEST_CASE("scp.local_damping.no_growth_when_the_model_fails_everywhere") {
  const DampingDisk d;
  const auto errs = d.errors();
  // Three vertices above err_l: more than 2% of 121.
  const double err_l = 0.5 * (errs[2].first + errs[3].first);
  REQUIRE(errs[2].first > errs[3].first);
  CHECK(overshoot_growth(d.topo, d.e0, d.target, d.constrained, err_l).cwiseAbs().maxCoeff() ==
        0.0);
  // Nothing above err_l, or no error at all: nothing grows either.
  CHECK(overshoot_growth(d.topo, d.e0, d.target, d.constrained, 2.0 * errs[0].first).maxCoeff() ==
        0.0);
  CHECK(overshoot_growth(d.topo, d.e0, d.target, d.constrained, 0.0).maxCoeff() == 0.0);
}

TEST_CASE("scp.local_damping.broken_faces_grow_by_the_cap") {
  const DampingDisk d;
  // An interior edge far longer than the other two sides of both its faces.
  mesh::Index edge = -1;
  for (mesh::Index e = 0; e < d.topo.num_edges && edge < 0; ++e) {
    if (d.topo.edge_halfedges[static_cast<size_t>(e)][1] != mesh::kInvalid) edge = e;
  }
  REQUIRE(edge >= 0);
  Eigen::VectorXd e_star = d.e0;
  e_star[edge] *= 100.0;
  REQUIRE(!curvature::check_metric(d.topo, e_star));
  std::set<mesh::Index> expect;
  for (const mesh::Index h : d.topo.edge_halfedges[static_cast<size_t>(edge)]) {
    for (const mesh::Index e : d.topo.face_edges[static_cast<size_t>(h / 3)]) expect.insert(e);
  }
  CHECK(expect.size() == 5);
  const Eigen::VectorXd g = overshoot_growth(d.topo, e_star, d.target, d.constrained, 0.1);
  for (mesh::Index e = 0; e < d.topo.num_edges; ++e) {
    CAPTURE(e);
    CHECK(g[e] == (expect.count(e) ? kGrowthCap : 0.0));
  }
}

TEST_CASE("scp.local_damping.advance_grows_caps_and_decays") {
  Eigen::VectorXd c;  // empty: all 1
  Eigen::VectorXd g(4);
  g << 0.0, 2.0, 3.5, 1.0;
  advance_damping(c, g);
  REQUIRE(c.size() == 4);
  CHECK(c[0] == 1.0);
  CHECK(c[1] == 2.0);
  CHECK(c[2] == 3.5);
  CHECK(c[3] == 1.0);  // a growth of 1 is none: the weight decays (and stays at 1)
  g << 0.0, 0.0, kMaxScale, 0.0;
  advance_damping(c, g);
  CHECK(c[1] == 1.0);  // max(1, kDecay * 2)
  CHECK(c[2] == kMaxScale);
  g.setZero();
  advance_damping(c, g);
  CHECK(c[2] == doctest::Approx(kDecay * kMaxScale));
  for (int k = 0; k < 10; ++k) advance_damping(c, g);
  CHECK(c.minCoeff() == 1.0);
  CHECK(c.maxCoeff() == 1.0);
}
