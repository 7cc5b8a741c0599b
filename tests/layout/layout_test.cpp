// Tests of layout/layout.h: flat metrics are reproduced (planar grid up to rigid motion by
// all pairwise distances; flat torus, cube with 8 cones, genus-2 voxel surface: every
// edge length on both seam sides, no flips, 2π angle sums at uncut vertices), components
// do not overlap, determinism, and the checks fail on non-flat or bad input.
#include "layout/layout.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "io/read_mesh.h"
#include "layout/cut_graph.h"
#include "layout/uv_checks.h"
#include "layout_meshes.h"
#include "mesh/topology.h"

namespace bdflat::layout {
namespace {

using mesh::Topology;
using testing::FlatMesh;

struct Run {
  Topology topo;
  CutGraph cut;
  std::vector<double> ell_sq;
  Layout layout;
};

Run run(const mesh::Mesh& m, std::vector<double> ell_sq = {}, std::vector<uint8_t> cone = {}) {
  Run r;
  auto t = mesh::build_topology(m);
  REQUIRE_MESSAGE(t.has_value(), (t ? "" : t.error().message));
  r.topo = std::move(t).value();
  r.ell_sq = ell_sq.empty() ? testing::lengths_3d(r.topo, m) : std::move(ell_sq);
  if (cone.empty()) cone = testing::cones_from_lengths(r.topo, r.ell_sq);
  auto g = compute_cut_graph(r.topo, cone);
  REQUIRE(g.has_value());
  r.cut = std::move(g).value();
  auto l = layout_from_lengths(r.topo, r.cut.cut_mesh, r.ell_sq);
  REQUIRE_MESSAGE(l.has_value(), (l ? "" : l.error().message));
  r.layout = std::move(l).value();
  return r;
}

// Independent length check: every face corner pair against ℓ², relative.
double max_length_error(const Run& r) {
  double worst = 0.0;
  for (size_t f = 0; f < r.topo.face_edges.size(); ++f) {
    const auto& t = r.cut.cut_mesh.face_cut_vertices[f];
    for (size_t k = 0; k < 3; ++k) {
      const auto& a = r.layout.uvs[static_cast<size_t>(t[(k + 1) % 3])];
      const auto& b = r.layout.uvs[static_cast<size_t>(t[(k + 2) % 3])];
      const double d = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      const double l = r.ell_sq[static_cast<size_t>(r.topo.face_edges[f][k])];
      worst = std::max(worst, std::abs(d - l) / l);
    }
  }
  return worst;
}

void check_valid(const Run& r, double tol = 1e-10) {
  const LayoutReport& rep = r.layout.report;
  INFO(rep.message);
  CHECK(rep.status == LayoutStatus::kValid);
  CHECK(rep.num_flipped == 0);
  CHECK(rep.num_degenerate == 0);
  CHECK(rep.max_length_error_rel < tol);
  CHECK(rep.max_seam_mismatch_rel < tol);
  CHECK(rep.max_angle_sum_error < tol);
  CHECK(max_length_error(r) < tol);
  auto areas = uv_face_areas(r.cut.cut_mesh.face_cut_vertices, r.layout.uvs);
  REQUIRE(areas.has_value());
  CHECK(areas->num_flipped == 0);
  CHECK(areas->min_area > 0.0);
}

TEST_CASE("layout.layout.planar_grid_up_to_rigid_motion") {
  const FlatMesh fm = testing::planar_grid(7, 5, 0.3);
  const Run r = run(fm.mesh);
  CHECK(r.cut.num_cut_edges == 0);
  check_valid(r);
  // No cut: cut vertex i = vertex i. All pairwise distances match the plane's (so the map is
  // a rigid motion or a reflection), and no face is flipped (so it is a rigid motion).
  REQUIRE(r.layout.uvs.size() == fm.mesh.positions.size());
  double worst = 0.0;
  for (size_t i = 0; i < r.layout.uvs.size(); ++i) {
    REQUIRE(r.cut.cut_mesh.cut_vertex_vertex[i] == static_cast<Index>(i));
    for (size_t j = i + 1; j < r.layout.uvs.size(); ++j) {
      const auto& p = fm.mesh.positions[i];
      const auto& q = fm.mesh.positions[j];
      const double d3 = std::hypot(p[0] - q[0], p[1] - q[1]);
      const double d2 = std::hypot(r.layout.uvs[i][0] - r.layout.uvs[j][0],
                                   r.layout.uvs[i][1] - r.layout.uvs[j][1]);
      worst = std::max(worst, std::abs(d3 - d2));
    }
  }
  CHECK(worst < 1e-10);
}

TEST_CASE("layout.layout.flat_torus") {
  const FlatMesh fm = testing::periodic_grid(12, 8, true);
  auto t = mesh::build_topology(fm.mesh);
  REQUIRE(t.has_value());
  double disagreement = 1.0;
  std::vector<double> l = testing::flat_lengths(*t, fm, &disagreement);
  REQUIRE(disagreement < 1e-14);
  const Run r = run(fm.mesh, l, std::vector<uint8_t>(static_cast<size_t>(t->num_vertices), 0));
  check_valid(r);
  // The torus of the grid (12 x 1, 8 x 1.3) has area 124.8: the disk covers it once.
  auto areas = uv_face_areas(r.cut.cut_mesh.face_cut_vertices, r.layout.uvs);
  REQUIRE(areas.has_value());
  CHECK(areas->total_area == doctest::Approx(12 * 8 * 1.3).epsilon(1e-12));
}

TEST_CASE("layout.layout.subdivided_cube_with_eight_cones") {
  const mesh::Mesh m = testing::voxel_surface({{0, 0, 0}}, 5);
  const Run r = run(m);
  check_valid(r);
  CHECK(r.cut.num_cut_edges > 0);
}

TEST_CASE("layout.layout.genus_two_voxel_surface") {
  std::vector<std::array<int, 3>> vox;
  for (int x = 0; x < 5; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (!(y == 1 && (x == 1 || x == 3))) vox.push_back({x, y, 0});
    }
  }
  const Run r = run(testing::voxel_surface(vox, 2));
  REQUIRE(r.topo.component_genus[0] == 2);
  check_valid(r);
}

TEST_CASE("layout.layout.all_cone_polyhedron") {
  // Octahedron: every vertex a cone (angle 4π/3); the cut is a spanning tree.
  mesh::Mesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  const Run r = run(m);
  CHECK(r.cut.num_cut_edges == 5);
  check_valid(r);
}

TEST_CASE("layout.layout.components_side_by_side") {
  mesh::Mesh m = testing::planar_grid(4, 3, 0.2).mesh;
  const mesh::Mesh cube = testing::voxel_surface({{0, 0, 0}}, 2);
  const auto off = m.num_vertices();
  for (auto p : cube.positions) m.positions.push_back({p[0], p[1], p[2] + 5});
  for (auto f : cube.faces) m.faces.push_back({f[0] + off, f[1] + off, f[2] + off});
  const Run r = run(m);
  REQUIRE(r.topo.num_components == 2);
  check_valid(r);
  // Bounding boxes of the two components: the second starts right of the first.
  std::array<double, 2> max_x{-1e300, -1e300}, min_x{1e300, 1e300};
  for (size_t f = 0; f < r.topo.face_component.size(); ++f) {
    const auto c = static_cast<size_t>(r.topo.face_component[f]);
    for (Index v : r.cut.cut_mesh.face_cut_vertices[f]) {
      max_x[c] = std::max(max_x[c], r.layout.uvs[static_cast<size_t>(v)][0]);
      min_x[c] = std::min(min_x[c], r.layout.uvs[static_cast<size_t>(v)][0]);
    }
  }
  CHECK(min_x[0] == doctest::Approx(0.0));
  CHECK(min_x[1] > max_x[0]);
}

TEST_CASE("layout.layout.deterministic") {
  const mesh::Mesh m = testing::voxel_surface({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, 3);
  const Run a = run(m), b = run(m);
  CHECK(a.cut.cut_mesh.edge_is_cut == b.cut.cut_mesh.edge_is_cut);
  REQUIRE(a.layout.uvs.size() == b.layout.uvs.size());
  bool same = true;
  for (size_t i = 0; i < a.layout.uvs.size(); ++i)
    same = same && a.layout.uvs[i] == b.layout.uvs[i];
  CHECK(same);
}

TEST_CASE("layout.layout.detects_non_flat_vertex") {
  // Lift the centre vertex of a grid: its angle sum drops below 2π, but no cone is declared,
  // so the fan around it cannot close: the closing face has wrong edge lengths.
  FlatMesh fm = testing::planar_grid(4, 4, 0.0);
  fm.mesh.positions[12][2] = 0.5;
  auto t = mesh::build_topology(fm.mesh);
  REQUIRE(t.has_value());
  const std::vector<double> l = testing::lengths_3d(*t, fm.mesh);
  std::vector<double> angle_sum;
  (void)testing::cones_from_lengths(*t, l, &angle_sum);
  REQUIRE(std::abs(2 * std::numbers::pi - angle_sum[12]) > 1e-2);
  const Run r = run(fm.mesh, l, std::vector<uint8_t>(static_cast<size_t>(t->num_vertices), 0));
  const LayoutReport& rep = r.layout.report;
  INFO(rep.message);
  CHECK(rep.status == LayoutStatus::kLengthMismatch);
  CHECK(rep.max_length_error_rel > 1e-3);
  CHECK(max_length_error(r) == doctest::Approx(rep.max_length_error_rel));
  // Where the mismatch lands is not local: each new vertex is placed from both ends of the
  // shared side (see layout.cpp), so the fan that cannot close spreads its error over the
  // faces developed after it. The check names some edge.
  REQUIRE(rep.worst_length_edge != mesh::kInvalid);
  // The UV angle sums still close to 2π (the ring around 12 winds once): that check sees
  // only fold-overs, the length check sees the curvature.
  CHECK(rep.max_angle_sum_error < 1e-9);
}

TEST_CASE("layout.layout.detects_winding_two") {
  // A disk fan of 8 right isosceles triangles around vertex 0 (metric angle sum 4π): the
  // development closes exactly and no face flips, but the one-ring winds twice.
  mesh::Mesh m;
  m.positions.push_back({0, 0, 0});
  for (int k = 0; k < 8; ++k) {
    m.positions.push_back(
        {std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4), 0});
  }
  for (Index k = 0; k < 8; ++k) m.faces.push_back({0, 1 + k, 1 + (k + 1) % 8});
  auto t = mesh::build_topology(m);
  REQUIRE(t.has_value());
  std::vector<double> l;
  for (const auto& ev : t->edge_vertices) l.push_back(ev[0] == 0 ? 1.0 : 2.0);  // legs 1, hyp √2
  const Run r = run(m, l, std::vector<uint8_t>(9, 0));
  const LayoutReport& rep = r.layout.report;
  INFO(rep.message);
  CHECK(rep.num_flipped == 0);
  CHECK(rep.max_length_error_rel < 1e-14);
  CHECK(rep.status == LayoutStatus::kNotFlat);
  CHECK(rep.worst_angle_vertex == 0);
  CHECK(rep.max_angle_sum_error == doctest::Approx(2 * std::numbers::pi));
}

TEST_CASE("layout.layout.invalid_metric_and_bad_input") {
  const FlatMesh fm = testing::planar_grid(2, 2, 0.0);
  auto t = mesh::build_topology(fm.mesh);
  REQUIRE(t.has_value());
  auto g = compute_cut_graph(*t, std::vector<uint8_t>(9, 0));
  REQUIRE(g.has_value());
  std::vector<double> l = testing::lengths_3d(*t, fm.mesh);

  SUBCASE("triangle inequality violated") {
    l[static_cast<size_t>(t->face_edges[0][0])] = 9.0;  // side 3 against sides ~1 and ~1.4
    auto lay = layout_from_lengths(*t, g->cut_mesh, l);
    REQUIRE(lay.has_value());
    CHECK(lay->report.status == LayoutStatus::kInvalidMetric);
    CHECK(lay->report.num_invalid_metric_faces >= 1);
  }
  SUBCASE("non-positive length names the edge") {
    l[3] = 0.0;
    auto lay = layout_from_lengths(*t, g->cut_mesh, l);
    REQUIRE_FALSE(lay.has_value());
    CHECK(lay.error().code == ErrorCode::kInvalidArgument);
    CHECK(lay.error().message.find("edge 3") != std::string::npos);
  }
  SUBCASE("a cut that separates the disk") {
    std::vector<uint8_t> cut(static_cast<size_t>(t->num_edges), 0);
    for (Index e = 0; e < t->num_edges; ++e) {  // the interior edges of the row y = 1
      const auto ev = t->edge_vertices[static_cast<size_t>(e)];
      cut[static_cast<size_t>(e)] = ev[0] / 3 == 1 && ev[1] / 3 == 1;
    }
    auto cm = build_cut_mesh(*t, cut);
    REQUIRE(cm.has_value());
    auto lay = layout_from_lengths(*t, *cm, l);
    REQUIRE_FALSE(lay.has_value());
    CHECK(lay.error().code == ErrorCode::kInvalidArgument);
    CHECK(lay.error().message.find("separates") != std::string::npos);
  }
  SUBCASE("wrong sizes") {
    l.pop_back();
    CHECK_FALSE(layout_from_lengths(*t, g->cut_mesh, l).has_value());
  }
  SUBCASE("settings") {
    CHECK_FALSE(Settings{.tol_length_rel = 0.0}.validate().has_value());
    CHECK_FALSE(Settings{.component_gap_rel = -1.0}.validate().has_value());
    CHECK_FALSE(layout_from_lengths(*t, g->cut_mesh, l, Settings{.tol_angle_abs = -1}).has_value());
  }
  SUBCASE("mirrored UVs are all flipped") {
    auto lay = layout_from_lengths(*t, g->cut_mesh, l);
    REQUIRE(lay.has_value());
    auto uvs = lay->uvs;
    for (auto& p : uvs) p[0] = -p[0];
    auto rep = check_layout(*t, g->cut_mesh, l, uvs);
    REQUIRE(rep.has_value());
    CHECK(rep->status == LayoutStatus::kFlipped);
    CHECK(rep->num_flipped == t->num_faces);
    CHECK(rep->max_length_error_rel < 1e-12);  // lengths are mirror-invariant
  }
}

// Runs the independent checker ../shared/tools/verify_uv.py on the layout written as an
// OBJ (v, vt, f v/vt) with the Th_hat cones as a sparse cone file; skipped without python3.
void check_with_verify_uv(const std::string& name,
                          const std::filesystem::path& obj,
                          const std::filesystem::path& th,
                          const mesh::Mesh& m,
                          const Run& r) {
  const std::filesystem::path tool =
      std::filesystem::path(BDFLAT_SHARED_TOOLS_DIR) / "verify_uv.py";
  if (!std::filesystem::exists(tool) || std::system("python3 --version > /dev/null 2>&1") != 0) {
    MESSAGE("verify_uv.py or python3 not available: independent check skipped");
    return;
  }
  const auto dir = std::filesystem::temp_directory_path() /
                   ("bdflat_layout_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "out.obj");
    out.precision(17);
    for (const auto& p : m.positions) out << "v " << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
    for (const auto& uv : r.layout.uvs) out << "vt " << uv[0] << ' ' << uv[1] << '\n';
    for (size_t f = 0; f < m.faces.size(); ++f) {
      out << 'f';
      for (size_t k = 0; k < 3; ++k) {
        out << ' ' << m.faces[f][k] + 1 << '/' << r.cut.cut_mesh.face_cut_vertices[f][k] + 1;
      }
      out << '\n';
    }
    std::ifstream in(th);
    std::ofstream cones(dir / "cones.txt");
    cones.precision(17);
    Index v = 0;
    for (double a; in >> a; ++v) cones << v << ' ' << a << '\n';
  }
  const std::string cmd = "python3 " + tool.string() + " " + obj.string() + " " +
                          (dir / "out.obj").string() + " --cones " + (dir / "cones.txt").string() +
                          " > " + (dir / "verify.json").string();
  const int rc = std::system(cmd.c_str());
  std::ifstream js(dir / "verify.json");
  const std::string summary((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  INFO(summary);
  CHECK(rc == 0);
  std::filesystem::remove_all(dir);
}

// A real flat cone metric: the seamless UV layouts shipped with penner-closed-myles induce
// per-face squared lengths that agree across seams (the transitions are rotations by
// multiples of π/2); cones from *_Th_hat. Our own cut and layout must realize it.
TEST_CASE("layout.layout.real_seamless_metric") {
  for (const std::string name : {"eight", "knot1", "holes3"}) {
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
    REQUIRE(m->face_uvs.size() == m->faces.size());
    auto t = mesh::build_topology(*m);
    REQUIRE(t.has_value());
    FlatMesh fm{*m, {}};
    for (const auto& fu : m->face_uvs) {
      fm.corner_xy.push_back({m->uvs[static_cast<size_t>(fu[0])],
                              m->uvs[static_cast<size_t>(fu[1])],
                              m->uvs[static_cast<size_t>(fu[2])]});
    }
    double disagreement = 1.0;
    const std::vector<double> l = testing::flat_lengths(*t, fm, &disagreement);
    double min_l = 1e300;
    for (double x : l) min_l = std::min(min_l, x);
    REQUIRE(disagreement < 1e-9 * min_l);  // the input really is a seamless flat metric
    std::ifstream in(th);
    std::vector<uint8_t> cone;
    for (double a; in >> a;) cone.push_back(std::abs(a - 2.0 * std::numbers::pi) > 1e-9 ? 1 : 0);
    REQUIRE(cone.size() == static_cast<size_t>(t->num_vertices));
    const Run r = run(*m, l, cone);
    check_valid(r, 1e-8);
    MESSAGE(name << ": " << r.layout.report.message);
    check_with_verify_uv(name, obj, th, *m, r);
  }
}

// Needles: a planar grid of 1 x 1e-3 cells (corner angles down to 0.057°, like the
// slivers of penner-closed-myles/block), rotated so that rounding is generic. Developing
// positions across the short edges multiplies the endpoints' errors by |long|/|short| per
// crossing, which compounds along the tree: the position-based placement reproduced the
// lengths only to 1.6e-7 (aspect 1e-3) / 1.3e-5 (1e-4) and the corner angles to 4.1e-9 /
// 6.4e-8. Propagating face rotations: 3.1e-9 / 2.4e-7 and 4.9e-11 / 4.3e-10; what is left
// is the closure of the double-rounded metric itself (its angle defects, printed).
TEST_CASE("layout.layout.needle_grid_keeps_its_digits") {
  struct Case {
    double aspect, max_length_rel, max_corner_angle;
  };
  for (const Case& cs : {Case{1e-3, 2e-8, 5e-10}, Case{1e-4, 2e-6, 5e-9}}) {
    CAPTURE(cs.aspect);
    FlatMesh fm = testing::planar_grid(24, 24, 0.3);
    const double c = std::cos(0.3), sn = std::sin(0.3);  // generic rounding: no axis alignment
    for (auto& p : fm.mesh.positions) {
      p = {c * p[0] - sn * cs.aspect * p[1], sn * p[0] + c * cs.aspect * p[1], 0.0};
    }
    const Run r = run(fm.mesh);
    MESSAGE(r.layout.report.message);
    CHECK(r.layout.report.num_flipped == 0);
    CHECK(max_length_error(r) < cs.max_length_rel);
    // Every UV corner angle (atan2 of the UVs) against the metric's corner angle (law of
    // cosines in long double): at a vertex on a seam the angle sum that verify_uv.py checks
    // at --angle-tol 1e-8 is a sum of these, not fixed by the winding.
    double worst = 0.0;
    std::vector<long double> defect(static_cast<size_t>(r.topo.num_vertices), 0.0L);
    for (size_t f = 0; f < r.topo.faces.size(); ++f) {
      const auto& t = r.cut.cut_mesh.face_cut_vertices[f];
      for (size_t k = 0; k < 3; ++k) {
        const auto& p = r.layout.uvs[static_cast<size_t>(t[k])];
        const auto& q = r.layout.uvs[static_cast<size_t>(t[(k + 1) % 3])];
        const auto& w = r.layout.uvs[static_cast<size_t>(t[(k + 2) % 3])];
        const double ux = q[0] - p[0], uy = q[1] - p[1], vx = w[0] - p[0], vy = w[1] - p[1];
        const double uv_angle = std::atan2(ux * vy - uy * vx, ux * vx + uy * vy);
        const auto& fe = r.topo.face_edges[f];
        const long double lk = r.ell_sq[static_cast<size_t>(fe[k])],
                          l1 = r.ell_sq[static_cast<size_t>(fe[(k + 1) % 3])],
                          l2 = r.ell_sq[static_cast<size_t>(fe[(k + 2) % 3])];
        const long double alpha = std::acos((l1 + l2 - lk) / (2.0L * std::sqrt(l1 * l2)));
        defect[static_cast<size_t>(r.topo.faces[f][k])] += alpha;
        worst = std::max(worst, std::abs(uv_angle - static_cast<double>(alpha)));
      }
    }
    long double max_defect = 0.0L;
    for (Index v = 0; v < r.topo.num_vertices; ++v) {
      if (!r.topo.vertex_on_boundary[static_cast<size_t>(v)]) {
        max_defect = std::max(max_defect, std::abs(defect[static_cast<size_t>(v)] -
                                                   2.0L * std::numbers::pi_v<long double>));
      }
    }
    MESSAGE("max corner angle error " << worst << ", max angle defect of the metric "
                                      << static_cast<double>(max_defect));
    CHECK(worst < cs.max_corner_angle);
  }
}

TEST_CASE("layout.status_names") {
  CHECK(std::string(to_string(LayoutStatus::kValid)) == "valid");
  CHECK(std::string(to_string(LayoutStatus::kNotFlat)) == "not_flat");
}

}  // namespace
}  // namespace bdflat::layout
