// pipeline::parametrize end to end on tests/data meshes: an already flat subdivided cube
// (V1 returns it unchanged, max √τ = 1), the 3D torus flattened without cones, a curved
// disk with a free boundary, honest non-flat reporting, bounds, V5's reference map and
// thread-count independence. UVs are checked independently with layout::uv_face_areas.
#include "pipeline/pipeline.h"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

#include "io/cones.h"
#include "io/read_mesh.h"
#include "layout/uv_checks.h"
#include "metric/triangle_metric.h"
#include "pipeline/face_bounds_file.h"

using namespace bdflat;

namespace {

const std::string kData = BDFLAT_TEST_DATA_DIR;

std::vector<double> flat_targets(const mesh::Topology& topo) {
  std::vector<double> th(static_cast<size_t>(topo.num_vertices), 2 * std::acos(-1.0));
  for (size_t v = 0; v < th.size(); ++v) {
    if (topo.vertex_on_boundary[v]) th[v] = std::numeric_limits<double>::quiet_NaN();
  }
  return th;
}

void check_uvs(const pipeline::Report& r) {
  auto areas = layout::uv_face_areas(r.cut.cut_mesh.face_cut_vertices, r.layout.uvs);
  REQUIRE(areas);
  CHECK(areas->num_flipped == 0);
  CHECK(areas->num_zero == 0);
  CHECK(areas->min_area > 0.0);
}

}  // namespace

TEST_CASE("pipeline.cube_grid_with_corner_cones_is_already_flat") {
  auto m = io::load_mesh(kData + "/cube_grid.obj");
  REQUIRE(m);
  auto cones = io::read_cones(kData + "/cube_grid_Th_hat", m->topology);
  REQUIRE(cones);
  CHECK(cones->num_cones == 8);
  auto r = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, {});
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->status == pipeline::Status::kFlat);
  CHECK(r->scp.iterations == 0);
  CHECK(r->distortion.sqrt_tau.max == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(r->distortion.k.max < 1e-9);
  CHECK(r->flips == 0);
  CHECK(r->num_cones == 8);
  check_uvs(*r);
}

TEST_CASE("pipeline.torus_without_cones") {
  auto m = io::load_mesh(kData + "/torus.obj");
  REQUIRE(m);
  REQUIRE(m->topology.genus() == 1);
  auto r = pipeline::parametrize(m->mesh, m->topology, flat_targets(m->topology), {});
  REQUIRE(r);
  INFO(r->message);
  CHECK(r->status == pipeline::Status::kFlat);
  CHECK(r->worst_angle_error <= 1e-10);
  CHECK(r->scp.iterations >= 1);
  CHECK(r->distortion.sqrt_tau.max > 1.0);
  CHECK(r->distortion.sqrt_tau.mean <= r->distortion.sqrt_tau.max);
  CHECK(r->layout.report.max_length_error_rel < 1e-8);
  CHECK(r->cut.num_cut_edges > 0);  // a torus needs two loops cut
  check_uvs(*r);
}

TEST_CASE("pipeline.disk_free_boundary_and_k_bound") {
  mesh::Mesh disk;  // a paraboloid cap: curved interior, free boundary
  const int n = 5;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n - 0.5, y = double(j) / n - 0.5;
      disk.positions.push_back({x, y, 0.6 * (x * x + y * y)});
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      disk.faces.push_back({a, b, c});
      disk.faces.push_back({a, c, d});
    }
  }
  auto topo = mesh::build_topology(disk);
  REQUIRE(topo);
  pipeline::Settings s;
  s.bounds.global.max_k_sq = 1.3 * 1.3;  // conformal-distortion cap on top of V1
  auto r = pipeline::parametrize(disk, *topo, flat_targets(*topo), s);
  REQUIRE(r);
  INFO(r->message);
  // The bound holds for the returned metric. (Its first subproblem is the regression
  // file tests/data/cbf/regression_stall_cap_disk_v1.cbf, which the IPM once failed.)
  const double K = (1 + r->distortion.k.max) / (1 - r->distortion.k.max);
  CHECK(K * K <= 1.3 * 1.3 * (1 + 2e-6));
  REQUIRE(r->status == pipeline::Status::kFlat);
  CHECK(r->distortion.sqrt_tau.max > 1.0);
  check_uvs(*r);
}

// cube.obj with its cone file, and settings that stop it after one SCP step, not flat.
struct CubeCase {
  io::LoadedMesh m;
  std::vector<double> theta;
  pipeline::Settings one_step;
};
CubeCase cube_case() {
  auto m = io::load_mesh(kData + "/cube.obj");
  REQUIRE(m);
  auto cones = io::read_cones(kData + "/cube_Th_hat", m->topology);
  REQUIRE(cones);
  CubeCase c{std::move(*m), cones->theta_hat, {}};
  c.one_step.scp.max_iterations = 1;
  c.one_step.scp.use_cetm = false;
  return c;
}

TEST_CASE("pipeline.not_flat_is_reported_not_hidden") {
  const CubeCase cc = cube_case();
  const auto& m = &cc.m;
  auto r = pipeline::parametrize(m->mesh, m->topology, cc.theta, cc.one_step);
  REQUIRE(r);
  CHECK(r->status == pipeline::Status::kNotFlat);
  CHECK(r->scp.reason == scp::StopReason::kMaxIterations);
  CHECK(r->worst_angle_error > 1e-3);
  CHECK(r->layout.uvs.size() == static_cast<size_t>(r->cut.cut_mesh.num_cut_vertices));
  CHECK(std::string(scp::to_string(r->status)) == "not_flat");
}

// Report::min_input_angle against the 3D corner angles (atan2(|u x w|, u . w)); a run that
// ends not flat on a mesh with a needle below 0.1° names it in its message, one without
// slivers does not.
TEST_CASE("pipeline.min_input_angle_and_the_sliver_note") {
  const CubeCase cc = cube_case();
  const auto& m = &cc.m;
  pipeline::Settings s = cc.one_step;
  s.scp.use_least_change = false;
  auto angle_3d = [](const mesh::Mesh& mm, int* face) {
    double best = 10.0;
    for (size_t f = 0; f < mm.faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const auto& p = mm.positions[static_cast<size_t>(mm.faces[f][k])];
        const auto& q = mm.positions[static_cast<size_t>(mm.faces[f][(k + 1) % 3])];
        const auto& o = mm.positions[static_cast<size_t>(mm.faces[f][(k + 2) % 3])];
        const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        const double w[3] = {o[0] - p[0], o[1] - p[1], o[2] - p[2]};
        const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                             u[0] * w[1] - u[1] * w[0]};
        const double a = std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                                    u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
        if (a < best) {
          best = a;
          *face = static_cast<int>(f);
        }
      }
    }
    return best;
  };
  int face = -1;
  auto plain = pipeline::parametrize(m->mesh, m->topology, cc.theta, s);
  REQUIRE(plain);
  CHECK(plain->min_input_angle == doctest::Approx(angle_3d(m->mesh, &face)).epsilon(1e-9));
  CHECK(plain->status == pipeline::Status::kNotFlat);
  CHECK(plain->message.find("nearly degenerate") == std::string::npos);
  // Face 0's third vertex moved to 1e-7 |ab| off the midpoint of its opposite edge ab.
  mesh::Mesh needle = m->mesh;
  const mesh::Tri t = needle.faces[0];
  const auto a = needle.positions[static_cast<size_t>(t[0])];
  const auto b = needle.positions[static_cast<size_t>(t[1])];
  auto& c = needle.positions[static_cast<size_t>(t[2])];
  double mid[3], d[3], ab[3], len = 0, dot = 0, dl = 0;
  for (int i = 0; i < 3; ++i) {
    mid[i] = 0.5 * (a[i] + b[i]);
    ab[i] = b[i] - a[i];
    d[i] = c[i] - mid[i];
    len += ab[i] * ab[i];
    dot += d[i] * ab[i];
  }
  for (int i = 0; i < 3; ++i) {
    d[i] -= dot / len * ab[i];  // orthogonal to ab
    dl += d[i] * d[i];
  }
  for (int i = 0; i < 3; ++i) c[i] = mid[i] + 1e-7 * std::sqrt(len / dl) * d[i];
  auto r = pipeline::parametrize(needle, m->topology, cc.theta, s);
  REQUIRE(r);
  CAPTURE(r->message);
  const double expect = angle_3d(needle, &face);
  CHECK(expect < 1e-5);
  CHECK(r->min_input_angle == doctest::Approx(expect).epsilon(1e-6));
  CHECK(r->min_input_angle_face == face);
  REQUIRE(r->status != pipeline::Status::kFlat);
  CHECK(r->message.find("nearly degenerate triangles (smallest corner angle") != std::string::npos);
}

TEST_CASE("pipeline.threads_do_not_change_the_result") {
  auto m = io::load_mesh(kData + "/torus2.obj");
  REQUIRE(m);
  auto cones = io::read_cones(kData + "/torus2_Th_hat", m->topology);
  REQUIRE(cones);
  pipeline::Settings s1, s2;
  s1.num_threads = 1;
  s2.num_threads = 2;
  auto a = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, s1);
  auto b = pipeline::parametrize(m->mesh, m->topology, cones->theta_hat, s2);
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->status == pipeline::Status::kFlat);
  REQUIRE(a->scp.e.size() == b->scp.e.size());
  CHECK((a->scp.e.array() == b->scp.e.array()).all());
  CHECK(a->scp.iterations == b->scp.iterations);
}

TEST_CASE("pipeline.reference_coords_of_an_isometric_map") {
  // UVs = the planar 3D coordinates rotated and scaled by 3: after area normalization the
  // reference metric is the identity (A0 = 1, η0 = 0).
  mesh::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.3, 0.8, 0}, {1.2, 0.9, 0}};
  m.faces = {{0, 1, 2}, {1, 3, 2}};
  auto topo = mesh::build_topology(m);
  REQUIRE(topo);
  const double c = std::cos(0.7), s = std::sin(0.7);
  std::vector<mesh::Vec2> uvs;
  for (const auto& p : m.positions)
    uvs.push_back({3 * (c * p[0] - s * p[1]), 3 * (s * p[0] + c * p[1])});
  auto e0 = curvature::squared_lengths_from_positions(*topo, m.positions);
  REQUIRE(e0);
  auto ref = pipeline::reference_coords(*topo, *e0, uvs, m.faces);
  REQUIRE(ref);
  for (const auto& r : *ref) {
    CHECK(r.A == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(r.re) < 1e-12);
    CHECK(std::abs(r.im) < 1e-12);
  }
  // A shear map: A0 = (σa² + σb²)/2 of the shear, |η0| = (σa² − σb²)/4 (scale-normalized).
  std::vector<mesh::Vec2> sheared;
  for (const auto& p : m.positions) sheared.push_back({p[0] + 0.5 * p[1], p[1]});
  auto ref2 = pipeline::reference_coords(*topo, *e0, sheared, m.faces);
  REQUIRE(ref2);
  // Singular values of [[1, .5], [0, 1]]: σa σb = 1 (area kept), σa² + σb² = 2.25.
  for (const auto& r : *ref2) {
    CHECK(r.A == doctest::Approx(2.25 / 2).epsilon(1e-12));
    CHECK(r.eta_abs() == doctest::Approx(std::sqrt(2.25 * 2.25 - 4) / 4).epsilon(1e-10));
  }
}

TEST_CASE("pipeline.face_bounds_file") {
  auto b = pipeline::parse_face_bounds("# comment\n1 2.0 - 3\n\n0 - 0.5 -  # tail\n", "t", 3);
  REQUIRE(b);
  CHECK((*b)[1].max_sigma_a_sq == 4.0);
  CHECK((*b)[1].max_k_sq == 9.0);
  CHECK(!(*b)[1].has_sigma_b());
  CHECK((*b)[0].min_sigma_b_sq == 0.25);
  CHECK(!(*b)[2].has_sigma_a());
  auto bad = pipeline::parse_face_bounds("5 1 1 2\n", "t", 3);
  REQUIRE(!bad);
  CHECK(bad.error().message.find("t:1") != std::string::npos);
  CHECK(!pipeline::parse_face_bounds("0 1 2\n", "t", 3));
  CHECK(!pipeline::parse_face_bounds("0 - - 0.5\n", "t", 3));  // K must be > 1
  CHECK(!pipeline::parse_face_bounds("0 1 2 -\n", "t", 3));    // σb ≥ 2 > σa ≤ 1: empty
}

// Lines split as the mesh readers split them: a lone "\r" (classic Mac OS) ends a line too;
// std::getline read such a file as one line ("expected 'face max_sigma min_sigma max_k'").
TEST_CASE("pipeline.face_bounds_file.carriage_return_line_ends") {
  for (const char* eol : {"\n", "\r\n", "\r"}) {
    const std::string e = eol;
    CAPTURE(e.size());
    auto b =
        pipeline::parse_face_bounds("# comment" + e + "1 2.0 - 3" + e + "0 - 0.5 -" + e, "t", 3);
    REQUIRE_MESSAGE(b.has_value(), (b ? "" : b.error().message));
    CHECK((*b)[1].max_sigma_a_sq == 4.0);
    CHECK((*b)[0].min_sigma_b_sq == 0.25);
    auto bad = pipeline::parse_face_bounds("0 - - -" + e + "1 - - -" + e + "7 1 1 2" + e, "t", 3);
    REQUIRE_FALSE(bad.has_value());
    CHECK_MESSAGE(bad.error().message.find("t:3: face index '7'") == 0, bad.error().message);
  }
}

// A bound whose square leaves the doubles (pipeline::squared_bound): kept where every face
// meets it, refused where none can. A subnormal bound was "not '-' or a number > 0".
TEST_CASE("pipeline.face_bounds_file.squares_past_the_doubles") {
  auto b = pipeline::parse_face_bounds("0 1e200 1e-320 1e200\n", "t", 1);
  REQUIRE(b);
  CHECK((*b)[0].min_sigma_b_sq == 0.0);  // sigma_b >= 1e-320: every valid face, no bound
  CHECK(!(*b)[0].has_sigma_a());         // sigma_a <= 1e200: sigma_a^2 <= inf
  CHECK(!(*b)[0].has_k());
  auto tiny_max = pipeline::parse_face_bounds("0 1e-320 - -\n", "t", 1);
  REQUIRE(!tiny_max);
  CHECK(tiny_max.error().message ==
        "t:1: bound '1e-320': no face can meet it (its square underflows to 0 in double "
        "precision)");
  auto huge_min = pipeline::parse_face_bounds("0 - 1e200 -\n", "t", 1);
  REQUIRE(!huge_min);
  CHECK(huge_min.error().message.find("overflows") != std::string::npos);
  using pipeline::BoundKind;
  CHECK(*pipeline::squared_bound(3.0, BoundKind::kMaxSigma, "x", "3") == 9.0);
  // a subnormal square is still a bound
  CHECK(*pipeline::squared_bound(1e-160, BoundKind::kMaxSigma, "x", "1e-160") > 0.0);
  // The range rule of --max-sigma / --min-sigma / --max-k, one for the CLI, API and file.
  CHECK(pipeline::squared_bound(0.0, BoundKind::kMinSigma, "m", "0").error().message ==
        "m must be > 0");
  CHECK(pipeline::squared_bound(std::nan(""), BoundKind::kMaxSigma, "m", "nan").error().message ==
        "m must be > 0");
  CHECK(pipeline::squared_bound(1.0, BoundKind::kMaxK, "k", "1").error().message ==
        "k must be > 1");
  auto k_file = pipeline::parse_face_bounds("0 - - 0.5\n", "t", 1);
  REQUIRE(!k_file);
  CHECK(k_file.error().message == "t:1: max K must be > 1");
}
