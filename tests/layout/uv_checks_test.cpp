// Tests of layout/uv_checks.h (known areas, orientation, errors) and of the cut-mesh
// invariant of layout/cut_mesh.h: faces across an uncut edge share both cut vertices of it,
// faces across a cut edge share none.
#include "layout/uv_checks.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "layout/cut_graph.h"
#include "layout_meshes.h"
#include "mesh/topology.h"

namespace bdflat::layout {
namespace {

TEST_CASE("layout.uv_checks.known_areas") {
  const std::vector<mesh::Vec2> uv = {{0, 0}, {2, 0}, {0, 3}, {4, 0}};
  auto s = uv_face_areas({{0, 1, 2}, {0, 2, 1}, {0, 1, 3}, {1, 2, 0}}, uv);
  REQUIRE(s.has_value());
  REQUIRE(s->signed_area.size() == 4);
  CHECK(s->signed_area[0] == 3.0);   // ½ · 2 · 3
  CHECK(s->signed_area[1] == -3.0);  // reversed orientation
  CHECK(s->signed_area[2] == 0.0);   // collinear
  CHECK(s->signed_area[3] == 3.0);   // cyclic shift keeps the sign
  CHECK(s->num_flipped == 1);
  CHECK(s->num_zero == 1);
  CHECK(s->total_area == 3.0);
  CHECK(s->min_area == -3.0);
  CHECK(s->min_area_face == 1);
}

TEST_CASE("layout.uv_checks.grid_area_sums_to_square") {
  const auto fm = testing::planar_grid(5, 4, 0.3);
  std::vector<mesh::Vec2> uv;
  for (const auto& p : fm.mesh.positions) uv.push_back({p[0], p[1]});
  auto s = uv_face_areas(fm.mesh.faces, uv);
  REQUIRE(s.has_value());
  CHECK(s->num_flipped == 0);
  CHECK(s->total_area == doctest::Approx(20.0).epsilon(1e-14));
}

TEST_CASE("layout.uv_checks.errors") {
  const std::vector<mesh::Vec2> uv = {
      {0, 0}, {1, 0}, {0, std::numeric_limits<double>::quiet_NaN()}};
  auto bad_index = uv_face_areas({{0, 1, 0}, {0, 1, 7}}, uv);
  REQUIRE_FALSE(bad_index.has_value());
  CHECK(bad_index.error().message.find("face 1") != std::string::npos);
  auto nan = uv_face_areas({{0, 1, 2}}, uv);
  REQUIRE_FALSE(nan.has_value());
  CHECK(nan.error().message.find("not finite") != std::string::npos);
}

TEST_CASE("layout.cut_mesh.shared_cut_vertices_follow_the_cut") {
  std::vector<std::array<int, 3>> vox = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0},
                                         {2, 1, 0}, {0, 2, 0}, {1, 2, 0}, {2, 2, 0}};
  const mesh::Mesh m = testing::voxel_surface(vox, 2);  // genus-1 ring
  auto t = mesh::build_topology(m);
  REQUIRE(t.has_value());
  const auto cone = testing::cones_from_lengths(*t, testing::lengths_3d(*t, m));
  auto g = compute_cut_graph(*t, cone);
  REQUIRE(g.has_value());
  const CutMesh& cm = g->cut_mesh;
  Index copies = 0;
  for (Index n : cm.vertex_num_copies) copies += n;
  CHECK(copies == cm.num_cut_vertices);
  for (Index h = 0; h < t->num_halfedges(); ++h) {
    const Index o = t->twin[static_cast<size_t>(h)];
    if (o == mesh::kInvalid) continue;
    const auto& a = cm.face_cut_vertices[static_cast<size_t>(h / 3)];
    const auto& b = cm.face_cut_vertices[static_cast<size_t>(o / 3)];
    // h runs tail -> head = corners k+1 -> k+2; its twin runs head -> tail.
    const Index at = a[static_cast<size_t>((h % 3 + 1) % 3)],
                ah = a[static_cast<size_t>((h % 3 + 2) % 3)];
    const Index bt = b[static_cast<size_t>((o % 3 + 2) % 3)],
                bh = b[static_cast<size_t>((o % 3 + 1) % 3)];
    const bool cut =
        cm.edge_is_cut[static_cast<size_t>(t->halfedge_edge[static_cast<size_t>(h)])] != 0;
    if (cut) {
      CHECK_FALSE((at == bt && ah == bh));
    } else {
      CHECK(at == bt);
      CHECK(ah == bh);
    }
  }
}

}  // namespace
}  // namespace bdflat::layout
