// Tests of layout/cut_graph.h and layout/cut_mesh.h: the cut mesh of every component is a
// disk (checked independently by building the cut mesh's own Topology: chi = 1, one
// boundary loop), the cut passes through all cones, no dangling branches, 2g leftover
// edges, determinism, errors.
#include "layout/cut_graph.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "io/read_mesh.h"
#include "layout_meshes.h"
#include "mesh/topology.h"

namespace bdflat::layout {
namespace {

using mesh::Topology;
using testing::FlatMesh;

Topology topo_of(const mesh::Mesh& m) {
  auto t = mesh::build_topology(m);
  REQUIRE_MESSAGE(t.has_value(), (t ? "" : t.error().message));
  return std::move(t).value();
}

// Independent disk check: topology of the cut mesh itself.
void check_cut_is_disk(const mesh::Mesh& m, const Topology& topo, const CutGraph& g) {
  const mesh::Mesh cut = testing::cut_as_mesh(m, g.cut_mesh);
  const Topology ct = topo_of(cut);
  CHECK(ct.num_components == topo.num_components);
  for (Index c = 0; c < ct.num_components; ++c) {
    CHECK(ct.component_euler[static_cast<size_t>(c)] == 1);
    CHECK(ct.component_boundary_loops[static_cast<size_t>(c)] == 1);
  }
  // Counting: V' = #cut vertices, E' = E + #cut edges, F' = F.
  CHECK(ct.num_vertices == g.cut_mesh.num_cut_vertices);
  CHECK(ct.num_edges == topo.num_edges + g.num_cut_edges);
  CHECK(g.cut_mesh.num_cut_vertices - (topo.num_edges + g.num_cut_edges) + topo.num_faces ==
        topo.num_components);
}

// Every cone and every vertex of cut degree 1 must be on the cut; degree-1 ones are cones.
void check_cones_and_no_dangling(const Topology& topo,
                                 const CutGraph& g,
                                 const std::vector<uint8_t>& cone) {
  std::vector<int> deg(static_cast<size_t>(topo.num_vertices), 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    const bool on = g.cut_mesh.edge_is_cut[static_cast<size_t>(e)] != 0 ||
                    topo.edge_halfedges[static_cast<size_t>(e)][1] == mesh::kInvalid;
    if (on) {
      for (Index v : topo.edge_vertices[static_cast<size_t>(e)]) ++deg[static_cast<size_t>(v)];
    }
  }
  for (size_t v = 0; v < deg.size(); ++v) {
    if (cone[v] != 0) CHECK_MESSAGE(deg[v] >= 1, "cone " << v << " not on the cut");
    if (deg[v] == 1) CHECK_MESSAGE(cone[v] != 0, "dangling cut branch ends at vertex " << v);
  }
}

TEST_CASE("layout.cut.disk_without_cones_needs_no_cut") {
  const FlatMesh fm = testing::planar_grid(6, 5, 0.2);
  const Topology topo = topo_of(fm.mesh);
  auto g = compute_cut_graph(topo, std::vector<uint8_t>(static_cast<size_t>(topo.num_vertices), 0));
  REQUIRE(g.has_value());
  CHECK(g->num_cut_edges == 0);
  CHECK(g->cut_mesh.num_cut_vertices == topo.num_vertices);
  CHECK(g->component_leftover_edges[0] == 0);
  check_cut_is_disk(fm.mesh, topo, *g);
}

TEST_CASE("layout.cut.disk_with_interior_cones_cuts_to_boundary") {
  const FlatMesh fm = testing::planar_grid(8, 8, 0.0);
  const Topology topo = topo_of(fm.mesh);
  std::vector<uint8_t> cone(static_cast<size_t>(topo.num_vertices), 0);
  cone[static_cast<size_t>(3 * 9 + 3)] = cone[static_cast<size_t>(5 * 9 + 6)] = 1;
  auto g = compute_cut_graph(topo, cone);
  REQUIRE(g.has_value());
  CHECK(g->num_cut_edges >= 2);  // each cone is >= 1 edge away from the boundary
  check_cones_and_no_dangling(topo, *g, cone);
  check_cut_is_disk(fm.mesh, topo, *g);
}

TEST_CASE("layout.cut.flat_torus_becomes_disk") {
  const FlatMesh fm = testing::periodic_grid(9, 7, true);
  const Topology topo = topo_of(fm.mesh);
  REQUIRE(topo.component_genus[0] == 1);
  std::vector<uint8_t> cone(static_cast<size_t>(topo.num_vertices), 0);
  auto g = compute_cut_graph(topo, cone);
  REQUIRE(g.has_value());
  CHECK(g->component_leftover_edges[0] == 2);  // 2g handle generators
  check_cones_and_no_dangling(topo, *g, cone);
  check_cut_is_disk(fm.mesh, topo, *g);
  // Pruned to the two generating loops through one vertex: a wedge of 2 circles, whose
  // vertex count equals its edge count minus 1.
  Index cut_vertices = 0;
  for (Index n : g->cut_mesh.vertex_num_copies) cut_vertices += n > 1 ? 1 : 0;
  CHECK(g->num_cut_edges == cut_vertices + 1);
}

TEST_CASE("layout.cut.open_cylinder_joins_both_loops") {
  const FlatMesh fm = testing::periodic_grid(10, 4, false);
  const Topology topo = topo_of(fm.mesh);
  REQUIRE(topo.component_boundary_loops[0] == 2);
  auto g = compute_cut_graph(topo, std::vector<uint8_t>(static_cast<size_t>(topo.num_vertices), 0));
  REQUIRE(g.has_value());
  CHECK(g->num_cut_edges == 4);  // one shortest path between the loops (4 rows)
  check_cut_is_disk(fm.mesh, topo, *g);
}

TEST_CASE("layout.cut.grid_with_holes_joins_all_loops") {
  FlatMesh fm = testing::planar_grid(9, 6, 0.1);
  // Remove the two triangles of cells (2,2), (6,3) and (6,2): two holes (one 2-cell hole).
  std::vector<mesh::Tri> faces;
  for (Index f = 0; f < fm.mesh.num_faces(); ++f) {
    const Index cell = f / 2, i = cell % 9, j = cell / 9;
    if ((i == 2 && j == 2) || (i == 6 && (j == 2 || j == 3))) continue;
    faces.push_back(fm.mesh.faces[static_cast<size_t>(f)]);
  }
  fm.mesh.faces = faces;
  const Topology topo = topo_of(fm.mesh);
  REQUIRE(topo.component_boundary_loops[0] == 3);
  std::vector<uint8_t> cone(static_cast<size_t>(topo.num_vertices), 0);
  auto g = compute_cut_graph(topo, cone);
  REQUIRE(g.has_value());
  check_cones_and_no_dangling(topo, *g, cone);
  check_cut_is_disk(fm.mesh, topo, *g);
}

TEST_CASE("layout.cut.subdivided_cube_cuts_through_its_corners") {
  const mesh::Mesh m = testing::voxel_surface({{0, 0, 0}}, 4);
  const Topology topo = topo_of(m);
  const auto cone = testing::cones_from_lengths(topo, testing::lengths_3d(topo, m));
  Index n_cones = 0;
  for (uint8_t c : cone) n_cones += c;
  REQUIRE(n_cones == 8);
  auto g = compute_cut_graph(topo, cone);
  REQUIRE(g.has_value());
  CHECK(g->component_leftover_edges[0] == 0);
  check_cones_and_no_dangling(topo, *g, cone);
  check_cut_is_disk(m, topo, *g);
}

// Cut degree of every vertex (cut edges only).
std::vector<int> cut_degree(const Topology& topo, const CutGraph& g) {
  std::vector<int> deg(static_cast<size_t>(topo.num_vertices), 0);
  for (Index e = 0; e < topo.num_edges; ++e) {
    if (g.cut_mesh.edge_is_cut[static_cast<size_t>(e)] == 0) continue;
    for (Index v : topo.edge_vertices[static_cast<size_t>(e)]) ++deg[static_cast<size_t>(v)];
  }
  return deg;
}

TEST_CASE("layout.cut.full_turn_cone_is_never_a_leaf") {
  // A cone of 2πk (k >= 2) at a leaf of the cut would keep one copy whose seam is the identity.
  // Each corner of a subdivided cube in turn is made such a cone (the flags only; the cut is
  // combinatorial): its cut degree becomes >= 2, the cut stays a disk through every cone.
  const mesh::Mesh m = testing::voxel_surface({{0, 0, 0}}, 4);
  const Topology topo = topo_of(m);
  const auto base = testing::cones_from_lengths(topo, testing::lengths_3d(topo, m));
  auto plain = compute_cut_graph(topo, base);
  REQUIRE(plain.has_value());
  const std::vector<int> deg0 = cut_degree(topo, *plain);
  int leaves = 0;
  for (size_t v = 0; v < base.size(); ++v) {
    if (base[v] == 0) continue;
    INFO("corner " << v << ", plain cut degree " << deg0[v]);
    leaves += deg0[v] == 1 ? 1 : 0;
    std::vector<uint8_t> cone = base;
    cone[v] = kFullTurnCone;
    auto g = compute_cut_graph(topo, cone);
    REQUIRE(g.has_value());
    CHECK(cut_degree(topo, *g)[v] >= 2);
    CHECK(g->cut_mesh.vertex_num_copies[v] >= 2);
    check_cones_and_no_dangling(topo, *g, cone);
    check_cut_is_disk(m, topo, *g);
  }
  CHECK(leaves >= 2);  // the plain cut has leaf corners, so the rule was exercised
  CHECK(full_turn_flag(4.0 * std::numbers::pi) == kFullTurnCone);
  CHECK(full_turn_flag(6.0 * std::numbers::pi) == kFullTurnCone);
  CHECK(full_turn_flag(2.5 * std::numbers::pi) == kCone);
  CHECK(full_turn_flag(1.5 * std::numbers::pi) == kCone);
}

TEST_CASE("layout.cut.genus_two_voxel_ring") {
  std::vector<std::array<int, 3>> vox;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (!(y == 1 && (x == 1 || x == 3))) vox.push_back({x, y, 0});
    }
  }
  const mesh::Mesh m = testing::voxel_surface(vox, 2);
  const Topology topo = topo_of(m);
  REQUIRE(topo.component_genus[0] == 2);
  const auto cone = testing::cones_from_lengths(topo, testing::lengths_3d(topo, m));
  auto g = compute_cut_graph(topo, cone);
  REQUIRE(g.has_value());
  CHECK(g->component_leftover_edges[0] == 4);
  check_cones_and_no_dangling(topo, *g, cone);
  check_cut_is_disk(m, topo, *g);

  SUBCASE("without pruning the cut is larger and still a disk") {
    auto raw = compute_cut_graph(topo, cone, CutSettings{.prune_dangling = false});
    REQUIRE(raw.has_value());
    CHECK(raw->num_cut_edges > g->num_cut_edges);
    check_cut_is_disk(m, topo, *raw);
  }
}

TEST_CASE("layout.cut.spheres_with_few_cones") {
  const mesh::Mesh tet = testing::voxel_surface({{0, 0, 0}}, 1);  // 8 vertices, 12 faces
  const Topology topo = topo_of(tet);
  std::vector<uint8_t> cone(static_cast<size_t>(topo.num_vertices), 0);
  SUBCASE("no cone: a path of two edges remains") {
    auto g = compute_cut_graph(topo, cone);
    REQUIRE(g.has_value());
    CHECK(g->num_cut_edges == 2);
    check_cut_is_disk(tet, topo, *g);
  }
  SUBCASE("one cone: two edges, one at the cone") {
    cone[5] = 1;
    auto g = compute_cut_graph(topo, cone);
    REQUIRE(g.has_value());
    REQUIRE(g->num_cut_edges == 2);
    CHECK(g->cut_mesh.vertex_num_copies[5] >= 1);
    bool at_cone = false;
    for (Index e = 0; e < topo.num_edges; ++e) {
      const auto ev = topo.edge_vertices[static_cast<size_t>(e)];
      if (g->cut_mesh.edge_is_cut[static_cast<size_t>(e)] != 0)
        at_cone = at_cone || ev[0] == 5 || ev[1] == 5;
    }
    CHECK(at_cone);
    check_cut_is_disk(tet, topo, *g);
  }
  SUBCASE("all vertices cones: a spanning tree") {
    std::fill(cone.begin(), cone.end(), 1);
    auto g = compute_cut_graph(topo, cone);
    REQUIRE(g.has_value());
    CHECK(g->num_cut_edges == topo.num_vertices - 1);
    check_cut_is_disk(tet, topo, *g);
  }
}

TEST_CASE("layout.cut.two_components_are_cut_separately") {
  mesh::Mesh m = testing::periodic_grid(6, 5, true).mesh;
  const mesh::Mesh disk = testing::planar_grid(3, 3, 0.0).mesh;
  const auto off = m.num_vertices();
  for (auto p : disk.positions) m.positions.push_back({p[0] + 10, p[1], p[2]});
  for (auto f : disk.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  const Topology topo = topo_of(m);
  REQUIRE(topo.num_components == 2);
  auto g = compute_cut_graph(topo, std::vector<uint8_t>(static_cast<size_t>(topo.num_vertices), 0));
  REQUIRE(g.has_value());
  check_cut_is_disk(m, topo, *g);
}

TEST_CASE("layout.cut.deterministic") {
  const mesh::Mesh m = testing::voxel_surface({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 3);
  const Topology topo = topo_of(m);
  const auto cone = testing::cones_from_lengths(topo, testing::lengths_3d(topo, m));
  auto a = compute_cut_graph(topo, cone);
  auto b = compute_cut_graph(topo, cone);
  REQUIRE((a.has_value() && b.has_value()));
  CHECK(a->cut_mesh.edge_is_cut == b->cut_mesh.edge_is_cut);
  CHECK(a->cut_mesh.face_cut_vertices == b->cut_mesh.face_cut_vertices);
  CHECK(a->cut_mesh.cut_vertex_vertex == b->cut_mesh.cut_vertex_vertex);
}

TEST_CASE("layout.cut.cone_flags_from_targets") {
  const Topology topo = topo_of(testing::planar_grid(2, 2, 0.0).mesh);  // vertex 4 interior
  const double nan = std::numeric_limits<double>::quiet_NaN(), tau = 2 * std::numbers::pi;
  std::vector<double> th(9, nan);
  auto none = cone_flags(topo, th);
  REQUIRE(none.has_value());
  CHECK(*none == std::vector<uint8_t>(9, 0));
  th[4] = tau + 1e-12;
  CHECK((*cone_flags(topo, th))[4] == 0);
  th[4] = 1.5 * std::numbers::pi;
  th[0] = 0.5 * std::numbers::pi;  // boundary corner: on the cut anyway, not a cone flag
  auto f = cone_flags(topo, th);
  REQUIRE(f.has_value());
  CHECK((*f)[4] == 1);
  CHECK((*f)[0] == 0);
  CHECK_FALSE(cone_flags(topo, std::vector<double>(3, tau)).has_value());
}

TEST_CASE("layout.cut.bad_input") {
  const Topology topo = topo_of(testing::planar_grid(2, 2, 0.0).mesh);
  auto g = compute_cut_graph(topo, std::vector<uint8_t>(3, 0));
  REQUIRE_FALSE(g.has_value());
  CHECK(g.error().code == ErrorCode::kInvalidArgument);
  CHECK(g.error().message.find("is_cone") != std::string::npos);
  auto cm = build_cut_mesh(topo, std::vector<uint8_t>(1, 0));
  REQUIRE_FALSE(cm.has_value());
  CHECK(cm.error().code == ErrorCode::kInvalidArgument);
  Topology broken = topo;
  broken.twin.pop_back();
  CHECK(compute_cut_graph(broken, std::vector<uint8_t>(9, 0)).error().code ==
        ErrorCode::kInvalidMesh);
}

// Real closed meshes with their prescribed cones (*_Th_hat, one target angle per vertex).
TEST_CASE("layout.cut.real_closed_meshes_with_th_hat_cones") {
  for (const std::string name : {"eight", "holes3", "knot1"}) {
    CAPTURE(name);
    const std::filesystem::path dir =
        std::filesystem::path(BDFLAT_SHARED_DATA_DIR) / "penner-closed-myles";
    const auto obj = dir / (name + ".obj"), th = dir / (name + "_Th_hat");
    if (!std::filesystem::exists(obj) || !std::filesystem::exists(th)) {
      MESSAGE("skipped: " << obj << " or its _Th_hat not present");
      continue;
    }
    auto m = io::read_mesh(obj.string());
    REQUIRE_MESSAGE(m.has_value(), (m ? "" : m.error().message));
    const Topology topo = topo_of(*m);
    std::ifstream in(th);
    std::vector<uint8_t> cone;
    for (double a; in >> a;) cone.push_back(std::abs(a - 2.0 * std::numbers::pi) > 1e-9 ? 1 : 0);
    REQUIRE(cone.size() == static_cast<size_t>(topo.num_vertices));
    auto g = compute_cut_graph(topo, cone);
    REQUIRE(g.has_value());
    CHECK(g->component_leftover_edges[0] == 2 * topo.component_genus[0]);
    check_cones_and_no_dangling(topo, *g, cone);
    check_cut_is_disk(*m, topo, *g);
  }
}

}  // namespace
}  // namespace bdflat::layout
