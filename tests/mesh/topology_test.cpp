// Topology of hand-built meshes (known V, E, F, chi, genus, loops), the invariant
// checker, rotation helpers against geometric angles, and one test per rejection.
#include "mesh/topology.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "mesh/mesh_builders.h"
#include "mesh/topology_checks.h"

namespace bdflat::mesh {
namespace {

using testing::bowtie;
using testing::cylinder;
using testing::grid_disk;
using testing::moebius;
using testing::tetrahedron;
using testing::torus;

Topology build_ok(const Mesh& m) {
  auto t = build_topology(m);
  REQUIRE_MESSAGE(t.has_value(), (t.has_value() ? std::string() : t.error().message));
  const Status s = check_topology_invariants(*t);
  CHECK_MESSAGE(s.has_value(), (s.has_value() ? std::string() : s.error().message));
  return std::move(t).value();
}

std::string build_error(const Mesh& m) {
  auto t = build_topology(m);
  REQUIRE_FALSE(t.has_value());
  CHECK(t.error().code == ErrorCode::kInvalidMesh);
  return t.error().message;
}

TEST_CASE("mesh.topology.tetrahedron") {
  const Topology t = build_ok(tetrahedron());
  CHECK(t.num_vertices == 4);
  CHECK(t.num_edges == 6);
  CHECK(t.num_faces == 4);
  CHECK(t.num_components == 1);
  CHECK(t.boundary_loops.empty());
  CHECK(t.euler_characteristic() == 2);
  CHECK(t.genus() == 0);
  for (Index h = 0; h < t.num_halfedges(); ++h) CHECK(t.twin[static_cast<size_t>(h)] != kInvalid);
  for (Index v = 0; v < 4; ++v) {
    CHECK(outgoing_halfedges(t, v).size() == 3);
    CHECK(t.vertex_on_boundary[static_cast<size_t>(v)] == 0);
  }
}

TEST_CASE("mesh.topology.disk") {
  const Index nx = 4, ny = 3;
  const Topology t = build_ok(grid_disk(nx, ny));
  CHECK(t.num_vertices == (nx + 1) * (ny + 1));
  CHECK(t.num_faces == 2 * nx * ny);
  CHECK(t.num_edges == nx * (ny + 1) + ny * (nx + 1) + nx * ny);
  CHECK(t.euler_characteristic() == 1);
  CHECK(t.genus() == 0);
  REQUIRE(t.boundary_loops.size() == 1);
  CHECK(t.boundary_loops[0].size() == static_cast<size_t>(2 * (nx + ny)));
  CHECK(t.component_boundary_loops[0] == 1);
  // Boundary vertices are exactly the grid's outer ring.
  Index nb = 0;
  for (uint8_t b : t.vertex_on_boundary) nb += b;
  CHECK(nb == 2 * (nx + ny));
}

TEST_CASE("mesh.topology.boundary_loop_is_ccw_for_ccw_disk") {
  const Mesh m = grid_disk(3, 3);
  const Topology t = build_ok(m);
  // Signed area of the loop polygon (shoelace) > 0: the loop follows face orientation.
  double area2 = 0;
  for (Index h : t.boundary_loops[0]) {
    const Vec3& p = m.positions[static_cast<size_t>(t.tail(h))];
    const Vec3& q = m.positions[static_cast<size_t>(t.head(h))];
    area2 += p[0] * q[1] - p[1] * q[0];
  }
  CHECK(area2 == doctest::Approx(2.0));
}

TEST_CASE("mesh.topology.cylinder_two_loops") {
  const Topology t = build_ok(cylinder(6, 3));
  CHECK(t.euler_characteristic() == 0);
  CHECK(t.boundary_loops.size() == 2);
  CHECK(t.genus() == 0);
  for (const auto& loop : t.boundary_loops) CHECK(loop.size() == 6);
}

TEST_CASE("mesh.topology.torus_genus_one") {
  const Topology t = build_ok(torus(6, 5));
  CHECK(t.num_vertices == 30);
  CHECK(t.num_edges == 90);
  CHECK(t.num_faces == 60);
  CHECK(t.euler_characteristic() == 0);
  CHECK(t.genus() == 1);
  CHECK(t.boundary_loops.empty());
}

TEST_CASE("mesh.topology.two_components") {
  Mesh a = tetrahedron();
  const Mesh b = grid_disk(2, 2);
  const Index off = a.num_vertices();
  for (const Vec3& p : b.positions) a.positions.push_back({p[0] + 5, p[1], p[2]});
  for (const Tri& f : b.faces) a.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  const Topology t = build_ok(a);
  REQUIRE(t.num_components == 2);
  CHECK(t.component_euler == std::vector<Index>{2, 1});
  CHECK(t.component_genus == std::vector<Index>{0, 0});
  CHECK(t.component_boundary_loops == std::vector<Index>{0, 1});
  CHECK(t.euler_characteristic() == 3);
  for (Index f = 0; f < 4; ++f) CHECK(t.face_component[static_cast<size_t>(f)] == 0);
  for (Index f = 4; f < t.num_faces; ++f) CHECK(t.face_component[static_cast<size_t>(f)] == 1);
  const auto vc = vertex_components(t);
  CHECK(vc[0] == 0);
  CHECK(vc.back() == 1);
}

TEST_CASE("mesh.topology.unreferenced_vertex_warns") {
  Mesh m = tetrahedron();
  m.positions.push_back({9, 9, 9});
  std::vector<std::string> warnings;
  auto t = build_topology(m, &warnings);
  REQUIRE(t.has_value());
  CHECK(check_topology_invariants(*t).has_value());
  CHECK(t->num_vertices == 5);
  CHECK(t->vertex_referenced[4] == 0);
  CHECK(t->vertex_halfedge[4] == kInvalid);
  CHECK(t->euler_characteristic() == 2);  // the ignored vertex does not count
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("1 unreferenced vertices") != std::string::npos);
  CHECK(outgoing_halfedges(*t, 4).empty());
}

TEST_CASE("mesh.topology.rotation_is_ccw") {
  const Mesh m = grid_disk(4, 4);
  const Topology t = build_ok(m);
  auto angle = [&](Index v, Index w) {
    const Vec3& p = m.positions[static_cast<size_t>(v)];
    const Vec3& q = m.positions[static_cast<size_t>(w)];
    return std::atan2(q[1] - p[1], q[0] - p[0]);
  };
  for (Index v = 0; v < t.num_vertices; ++v) {
    const auto nb = vertex_neighbors(t, v);
    const auto out = outgoing_halfedges(t, v);
    const bool bdry = t.vertex_on_boundary[static_cast<size_t>(v)] != 0;
    CHECK(nb.size() == out.size() + (bdry ? 1u : 0u));
    CHECK(vertex_faces(t, v).size() == out.size());
    if (bdry) CHECK(t.is_boundary_halfedge(out.front()));
    // Consecutive neighbours turn ccw by (0, pi); the total turn is 2 pi (interior) or <= pi.
    double total = 0;
    for (size_t i = 0; i + 1 < nb.size(); ++i) {
      double d = angle(v, nb[i + 1]) - angle(v, nb[i]);
      while (d <= 0) d += 2 * M_PI;
      CHECK(d < M_PI);
      total += d;
    }
    if (!bdry) {
      double d = angle(v, nb.front()) - angle(v, nb.back());
      while (d <= 0) d += 2 * M_PI;
      total += d;
      CHECK(total == doctest::Approx(2 * M_PI));
    } else {
      CHECK(total <= M_PI + 1e-12);
    }
  }
}

TEST_CASE("mesh.topology.invariants_under_random_relabeling") {
  const unsigned seed = 12345;
  std::mt19937 rng(seed);
  INFO("seed " << seed);
  for (int trial = 0; trial < 5; ++trial) {
    Mesh m = (trial % 2 == 0) ? torus(7, 5) : cylinder(8, 4);
    std::vector<Index> perm(m.positions.size());
    for (size_t i = 0; i < perm.size(); ++i) perm[i] = static_cast<Index>(i);
    std::shuffle(perm.begin(), perm.end(), rng);
    Mesh r = m;
    for (size_t i = 0; i < perm.size(); ++i)
      r.positions[static_cast<size_t>(perm[i])] = m.positions[i];
    for (Tri& f : r.faces) {
      for (Index& v : f) v = perm[static_cast<size_t>(v)];
      std::rotate(f.begin(), f.begin() + (rng() % 3), f.end());
    }
    std::shuffle(r.faces.begin(), r.faces.end(), rng);
    const Topology a = build_ok(m);
    const Topology b = build_ok(r);
    CHECK(a.num_edges == b.num_edges);
    CHECK(a.euler_characteristic() == b.euler_characteristic());
    CHECK(a.genus() == b.genus());
    CHECK(a.boundary_loops.size() == b.boundary_loops.size());
  }
}

TEST_CASE("mesh.topology.deterministic") {
  const Topology a = build_ok(torus(5, 4));
  const Topology b = build_ok(torus(5, 4));
  CHECK(a.twin == b.twin);
  CHECK(a.halfedge_edge == b.halfedge_edge);
  CHECK(a.vertex_halfedge == b.vertex_halfedge);
}

TEST_CASE("mesh.topology.rejects") {
  SUBCASE("empty") { CHECK(build_error(Mesh{}).find("empty mesh") != std::string::npos); }
  SUBCASE("index out of range") {
    Mesh m = tetrahedron();
    m.faces[2][1] = 7;
    const std::string e = build_error(m);
    CHECK(e.find("face 2") != std::string::npos);
    CHECK(e.find("out of range") != std::string::npos);
  }
  SUBCASE("repeated vertex") {
    Mesh m = tetrahedron();
    m.faces[1] = {0, 3, 3};
    CHECK(build_error(m).find("face 1 (vertices 0, 3, 3) repeats vertex 3") != std::string::npos);
  }
  SUBCASE("non-manifold edge") {
    Mesh m = tetrahedron();
    m.positions.push_back({1, 1, 1});
    m.faces.push_back({0, 1, 4});
    const std::string e = build_error(m);
    CHECK(e.find("non-manifold edge (0, 1): shared by 3 faces (0, 1, 4)") != std::string::npos);
  }
  SUBCASE("inconsistent orientation") {
    Mesh m = tetrahedron();
    std::swap(m.faces[3][0], m.faces[3][1]);
    const std::string e = build_error(m);
    CHECK(e.find("inconsistent orientation") != std::string::npos);
    CHECK(e.find("face 3") != std::string::npos);
  }
  SUBCASE("moebius") {
    const std::string e = build_error(moebius(6));
    CHECK(e.find("inconsistent orientation") != std::string::npos);
    CHECK(e.find("Moebius") != std::string::npos);
  }
  SUBCASE("bowtie") {
    CHECK(build_error(bowtie()).find("non-manifold vertex 0") != std::string::npos);
  }
  SUBCASE("closed bowtie: two tetrahedra sharing a vertex") {
    Mesh m = tetrahedron();
    for (Index i = 1; i < 4; ++i) {
      const Vec3 p = m.positions[static_cast<size_t>(i)];
      m.positions.push_back({-p[0], -p[1], -p[2]});
    }
    for (Index f = 0; f < 4; ++f) {
      Tri t = m.faces[static_cast<size_t>(f)];
      for (Index& v : t) v = (v == 0) ? 0 : v + 3;
      m.faces.push_back(t);
    }
    CHECK(build_error(m).find("non-manifold vertex 0") != std::string::npos);
  }
  SUBCASE("duplicate triangle") {
    Mesh m = grid_disk(2, 2);
    m.faces.push_back({m.faces[3][1], m.faces[3][2], m.faces[3][0]});
    const std::string e = build_error(m);
    CHECK(e.find("duplicate triangle: face 3") != std::string::npos);
    CHECK(e.find("and face 8") != std::string::npos);
  }
  SUBCASE("NaN coordinate") {
    Mesh m = tetrahedron();
    m.positions[2][1] = std::nan("");
    CHECK(build_error(m).find("vertex 2 has a non-finite coordinate") != std::string::npos);
  }
  SUBCASE("Inf coordinate") {
    Mesh m = tetrahedron();
    m.positions[3][0] = HUGE_VAL;
    CHECK(build_error(m).find("vertex 3 has a non-finite") != std::string::npos);
  }
  SUBCASE("zero-area triangle") {
    Mesh m = grid_disk(2, 1);
    m.positions[1] = {0.5, 0.0, 0.0};
    m.positions[4] = {0.5, 0.0, 0.0};  // collapses faces 0.. onto the x axis
    const std::string e = build_error(m);
    CHECK(e.find("has zero area") != std::string::npos);
    CHECK(e.find("face 0") != std::string::npos);
  }
  SUBCASE("a size outside 1e-70 .. 1e70 (squared lengths squared would overflow)") {
    for (const double scale : {1e80, 1e-80, 1e300}) {
      CAPTURE(scale);
      Mesh m = tetrahedron();
      for (auto& p : m.positions) {
        for (double& x : p) x *= scale;
      }
      CHECK(build_error(m).find("bounding box diagonal") != std::string::npos);
    }
    for (const double scale : {1e60, 1e-60}) {
      Mesh m = tetrahedron();
      for (auto& p : m.positions) {
        for (double& x : p) x *= scale;
      }
      CHECK(build_topology(m).has_value());
    }
  }
  SUBCASE("sliver above tolerance is accepted") {
    Mesh m = tetrahedron();
    m.positions[3] = {0.5, 0.5, 1e-6};
    CHECK(build_topology(m).has_value());
  }
}

TEST_CASE("mesh.topology.geometry_check_can_be_disabled") {
  Mesh m = tetrahedron();
  m.positions[0][0] = std::nan("");
  TopologyOptions opt;
  opt.check_geometry = false;
  CHECK(build_topology(m, opt).has_value());
  opt.relative_area_tolerance = -1;
  CHECK_FALSE(opt.validate().has_value());
}

}  // namespace
}  // namespace bdflat::mesh
