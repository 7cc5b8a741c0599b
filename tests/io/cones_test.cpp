// Cone files: Th_hat and sparse layouts, 0/1-based, curvature input, free boundary
// vertices, Gauss-Bonnet residual (checked against hand sums), renormalization of
// the 6-digit movingcones kitten, and one test per malformed case.
#include "io/cones.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "io/read_mesh.h"
#include "support/test_data.h"

namespace bdflat::io {
namespace {

using test::kData;

mesh::Topology topo_of(const std::string& file) {
  auto m = load_mesh(kData + "/" + file);
  REQUIRE_MESSAGE(m.has_value(), (m ? "" : m.error().message));
  return m->topology;
}

ConeTargets parse_ok(const std::string& text,
                     const mesh::Topology& t,
                     const ConeReadOptions& o = {}) {
  auto c = parse_cones(text, "mem.cones", t, o);
  REQUIRE_MESSAGE(c.has_value(), (c ? "" : c.error().message));
  return std::move(c).value();
}

std::string parse_err(const std::string& text,
                      const mesh::Topology& t,
                      const ConeReadOptions& o = {}) {
  auto c = parse_cones(text, "mem.cones", t, o);
  REQUIRE_FALSE(c.has_value());
  CHECK(c.error().code == ErrorCode::kInvalidCones);
  return c.error().message;
}

using test::contains;

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

TEST_CASE("io.cones.th_hat_cube_grid") {
  const mesh::Topology t = topo_of("cube_grid.obj");
  auto c = read_cones(kData + "/cube_grid_Th_hat", t);
  REQUIRE_MESSAGE(c.has_value(), (c ? "" : c.error().message));
  CHECK(c->format == ConeFormat::kThHat);
  CHECK(c->num_prescribed == 56);
  CHECK(c->num_cones == 8);
  CHECK(c->min_cone_angle == doctest::Approx(1.5 * M_PI));
  CHECK(c->max_cone_angle == doctest::Approx(1.5 * M_PI));
  CHECK(c->gauss_bonnet_checked);
  CHECK(c->gauss_bonnet_residual < 1e-12);
}

TEST_CASE("io.cones.shipped_th_hat_files") {
  for (const char* name : {"cube", "torus2"}) {
    INFO(name);
    const mesh::Topology t = topo_of(std::string(name) + ".obj");
    auto c = read_cones(kData + "/" + name + "_Th_hat", t);
    REQUIRE_MESSAGE(c.has_value(), (c ? "" : c.error().message));
    CHECK(c->gauss_bonnet_residual < 1e-12);
    CHECK(c->num_cones == (std::string(name) == "cube" ? 8 : 0));
  }
}

TEST_CASE("io.cones.sparse_tetrahedron") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  // theta = pi at every vertex: sum K = 4 pi = 2 pi chi.
  const std::string pi = num(M_PI);
  const ConeTargets a =
      parse_ok("# all four\n0 " + pi + "\n1 " + pi + "\n2 " + pi + "\n3 " + pi + "\n", t);
  CHECK(a.format == ConeFormat::kSparse);
  CHECK(a.num_cones == 4);
  CHECK(a.gauss_bonnet_residual < 1e-14);
  // Same, 1-based curvature K = pi.
  ConeReadOptions o;
  o.one_based = true;
  o.values_are_curvature = true;
  const ConeTargets b =
      parse_ok("1 " + pi + "\n2 " + pi + "\n3 " + pi + "\n4 " + pi + "  # last\n", t, o);
  CHECK(b.theta_hat == a.theta_hat);
  // An interior vertex not listed is flat (2 pi).
  const ConeTargets d =
      parse_ok("0 " + num(0.5 * M_PI) + "\n1 " + num(0.5 * M_PI) + "\n2 " + pi + "\n", t,
               ConeReadOptions{ConeFormat::kSparse, false, false, false, 1e-4, 1e-6});
  CHECK(d.theta_hat[3] == 2 * M_PI);
  CHECK(d.prescribed[3] == 1);
  CHECK(d.num_cones == 3);
}

// "free" instead of a value: no target there (NaN, not prescribed), in both layouts;
// Gauss-Bonnet is then unchecked for the component, but the free angles need room.
TEST_CASE("io.cones.free_keyword") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  const std::string pi = num(M_PI);
  const ConeTargets a = parse_ok("0 " + pi + "\n1 " + pi + "\n2 " + pi + "\n3 free\n", t);
  CHECK(std::isnan(a.theta_hat[3]));
  CHECK(a.prescribed[3] == 0);
  CHECK(a.num_free == 1);
  CHECK(a.num_prescribed == 3);
  CHECK_FALSE(a.gauss_bonnet_checked);
  // Th_hat layout too.
  const ConeTargets b = parse_ok(pi + "\nfree\n" + pi + "\n" + pi + "\n", t);
  CHECK(std::isnan(b.theta_hat[1]));
  CHECK(b.num_free == 1);
  // Two free corners with the other two at 2.5pi (curvature -0.5pi each; below the 3pi
  // their three triangles allow): by Gauss-Bonnet the free ones carry curvature 4pi + pi =
  // 5pi, more than their 2 * 2pi: an error.
  const std::string big = num(2.5 * M_PI);
  const std::string e = parse_err("0 " + big + "\n1 " + big + "\n2 free\n3 free\n", t);
  CHECK(e.find("free interior vertices") != std::string::npos);
  CHECK(parse_err("0 fre\n1 " + pi + "\n2 " + pi + "\n3 " + pi + "\n", t).find("non-numeric") !=
        std::string::npos);
}

TEST_CASE("io.cones.boundary_free_and_prescribed") {
  const mesh::Topology t = topo_of("grid_disk.obj");  // 5x5 vertices, vertex 0 a corner
  // Sparse: boundary vertices not listed are free: Gauss-Bonnet not checkable.
  const ConeTargets a = parse_ok("12 " + num(1.5 * M_PI) + "\n", t);
  CHECK(std::isnan(a.theta_hat[0]));
  CHECK(a.prescribed[0] == 0);
  CHECK(a.prescribed[12] == 1);
  CHECK_FALSE(a.gauss_bonnet_checked);
  CHECK(std::isnan(a.component_residual[0]));
  CHECK(a.warnings.size() == 1);
  // Th_hat: straight boundary pi, corners pi/2: sum K = 4 * pi/2 = 2 pi chi (chi = 1).
  std::string th;
  for (mesh::Index v = 0; v < 25; ++v) {
    const int i = v % 5, j = v / 5;
    const bool corner = (i == 0 || i == 4) && (j == 0 || j == 4);
    const bool bdry = i == 0 || i == 4 || j == 0 || j == 4;
    th += num(corner ? 0.5 * M_PI : bdry ? M_PI : 2 * M_PI) + "\n";
  }
  const ConeTargets b = parse_ok(th, t);
  CHECK(b.gauss_bonnet_checked);
  CHECK(b.gauss_bonnet_residual < 1e-14);
  CHECK(b.num_cones == 4);  // the corners; straight boundary vertices are not cones
  // Boundary curvature: theta = pi - K.
  ConeReadOptions o;
  o.values_are_curvature = true;
  const ConeTargets c = parse_ok("0 " + num(0.5 * M_PI) + "\n", t, o);
  CHECK(c.theta_hat[0] == doctest::Approx(0.5 * M_PI));
}

TEST_CASE("io.cones.gauss_bonnet_residual_matches_hand_sum") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  const std::string text = "0 3\n1 3\n2 3\n3 3\n";
  ConeReadOptions o;
  o.gauss_bonnet_tolerance = 100;
  const ConeTargets c = parse_ok(text, t, o);
  CHECK(c.component_residual[0] == doctest::Approx(4 * (2 * M_PI - 3) - 4 * M_PI).epsilon(1e-15));
  const std::string e = parse_err(text, t);
  CHECK(contains(e, "mem.cones: Gauss-Bonnet violated on component 0"));
  CHECK(contains(e, "residual 5.664e-01"));
}

TEST_CASE("io.cones.renormalize") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  const std::string pi6 = "3.14159";  // 6 digits, like movingcones
  const std::string text = "0 " + pi6 + "\n1 " + pi6 + "\n2 " + pi6 + "\n3 " + pi6 + "\n";
  ConeReadOptions o;
  o.values_are_curvature = true;
  CHECK(contains(parse_err(text, t, o), "can be spread over the cones with --cones-renormalize"));
  o.renormalize = true;
  const ConeTargets c = parse_ok(text, t, o);
  CHECK(c.gauss_bonnet_residual < 1e-14);
  CHECK(c.renormalized_by == doctest::Approx(4 * (M_PI - 3.14159)).epsilon(1e-6));
  for (double th : c.theta_hat) CHECK(th == doctest::Approx(M_PI).epsilon(1e-14));
  o.renormalize_limit = 1e-7;
  CHECK(contains(parse_err(text, t, o), "too large for --cones-renormalize"));
}

// A residual inside --cones-tolerance but above print rounding (1e-9) is spread over the
// cones with a warning (kept, the map could never become flat); rounding-size ones are kept.
TEST_CASE("io.cones.residual_inside_the_tolerance_is_spread") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  for (const double r : {1e-8, 1e-12}) {
    CAPTURE(r);
    const std::string k = num(M_PI + r / 4);  // four curvatures summing to 4π + r
    const std::string text = "0 " + k + "\n1 " + k + "\n2 " + k + "\n3 " + k + "\n";
    ConeReadOptions o;
    o.values_are_curvature = true;
    const ConeTargets c = parse_ok(text, t, o);
    if (r > 1e-9) {
      CHECK(c.renormalized_by == doctest::Approx(r).epsilon(1e-3));
      CHECK(c.gauss_bonnet_residual < 1e-14);
      REQUIRE(c.warnings.size() == 1);
      CHECK(contains(c.warnings[0], "spread over the cones"));
    } else {
      CHECK(c.renormalized_by == 0);
      CHECK(c.warnings.empty());
      CHECK(c.gauss_bonnet_residual == doctest::Approx(r).epsilon(0.5));
    }
  }
}

// Spread per component: on two tetrahedra, a residual of 1e-8 on one is spread while 5e-4 on
// the other (inside a tolerance of 1e-3) is left as it is, and a residual beyond the
// tolerance is the Gauss-Bonnet error of its component, not a renormalization error.
TEST_CASE("io.cones.residual_spread_per_component") {
  auto one = read_mesh(kData + "/tetrahedron.obj");
  REQUIRE(one);
  mesh::Mesh two = *one;
  for (const auto& p : one->positions) two.positions.push_back({p[0] + 10.0, p[1], p[2]});
  for (const auto& f : one->faces) two.faces.push_back({f[0] + 4, f[1] + 4, f[2] + 4});
  auto t = mesh::build_topology(two);
  REQUIRE(t);
  auto text = [](double r0, double r1) {
    std::string s;
    for (int v = 0; v < 8; ++v)
      s += std::to_string(v) + " " + num(M_PI + (v < 4 ? r0 : r1) / 4) + "\n";
    return s;
  };
  ConeReadOptions o;
  o.values_are_curvature = true;
  o.gauss_bonnet_tolerance = 1e-3;
  const ConeTargets c = parse_ok(text(1e-8, 5e-4), *t, o);
  CHECK(c.renormalized_by == doctest::Approx(1e-8).epsilon(1e-3));
  REQUIRE(c.component_residual.size() == 2);
  CHECK(std::fabs(c.component_residual[0]) < 1e-14);
  CHECK(c.component_residual[1] == doctest::Approx(5e-4).epsilon(1e-6));
  ConeReadOptions d;
  d.values_are_curvature = true;
  const std::string e = parse_err(text(1e-8, 1e-2), *t, d);
  CHECK(contains(e, "Gauss-Bonnet violated on component 1"));
  CHECK_FALSE(contains(e, "too large for --cones-renormalize"));
}

TEST_CASE("io.cones.errors") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  CHECK(
      contains(parse_err("0 1\n0 1\n", t), "mem.cones:2: vertex 0 given twice (first on line 1)"));
  CHECK(contains(parse_err("x 1\n", t), "mem.cones:1: missing or non-numeric vertex index 'x'"));
  CHECK(
      contains(parse_err("0 -1\n", t), "mem.cones:1: vertex 0: target angle -1 must be positive"));
  CHECK(contains(parse_err("0 0\n", t), "must be positive"));
  CHECK(contains(parse_err("0 nan\n", t), "value is NaN/Inf"));
  CHECK(
      contains(parse_err("1\n2\n3\n", t), "Th_hat file has 3 values but the mesh has 4 vertices"));
  CHECK(contains(parse_err("1 2 3\n", t),
                 "mem.cones:1: cannot recognize the cone file format: 3 columns"));
  CHECK(contains(parse_err("# only comments\n", t), "empty cone file"));
  ConeReadOptions one;
  one.one_based = true;
  CHECK(contains(parse_err("0 3\n", t, one), "vertex index 0 out of range (1-based, [1, 4]"));
  ConeReadOptions th;
  th.format = ConeFormat::kThHat;
  CHECK(contains(parse_err("0 1\n1 1\n2 1\n3 1\n", t, th),
                 "mem.cones:1: Th_hat line must hold exactly one value"));
}

TEST_CASE("io.cones.angle_beyond_its_triangles") {
  // Every vertex of the tetrahedron has 3 triangles, each contributing an angle below pi, so
  // 3 pi there is out of reach of any metric; Gauss-Bonnet holds (the rest share pi).
  const mesh::Topology t = topo_of("tetrahedron.obj");
  const std::string rest = num(M_PI / 3);
  const std::string msg =
      parse_err("0 " + num(3 * M_PI) + "\n1 " + rest + "\n2 " + rest + "\n3 " + rest + "\n", t);
  CHECK(contains(msg, "mem.cones:1: vertex 0: target angle 540 deg = 3 pi but only 3 triangles"));
  CHECK(contains(msg, "lower the angle or refine the mesh around the vertex"));
  ConeReadOptions one;
  one.one_based = true;
  CHECK(contains(
      parse_err("2 " + rest + "\n1 " + rest + "\n3 " + rest + "\n4 " + num(3 * M_PI) + "\n", t,
                one),
      "mem.cones:4: vertex 4: target angle 540 deg"));
  // Just below the limit it is accepted (2.9 pi and 1.1 pi / 3).
  const std::string r2 = num(1.1 * M_PI / 3);
  const ConeTargets ok =
      parse_ok("0 " + num(2.9 * M_PI) + "\n1 " + r2 + "\n2 " + r2 + "\n3 " + r2 + "\n", t);
  CHECK(ok.theta_hat[0] == doctest::Approx(2.9 * M_PI));
  // The same check on targets given in memory (no file line to name).
  auto c = check_targets({3 * M_PI, M_PI / 3, M_PI / 3, M_PI / 3}, "targets", t, {});
  REQUIRE_FALSE(c.has_value());
  CHECK(contains(c.error().message, "targets: vertex 0: target angle 540 deg"));
}

TEST_CASE("io.cones.bad_files") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  struct Case {
    const char* file;
    const char* expect;
  };
  for (const Case& c :
       {Case{"cones_gauss_bonnet.txt", "Gauss-Bonnet violated on component 0"},
        Case{"cones_missing_vertex.txt", "cones_missing_vertex.txt:3: vertex index 7 out of range"},
        Case{"cones_non_numeric.txt",
             "cones_non_numeric.txt:2: vertex 1: non-numeric value 'pi'"}}) {
    auto r = read_cones(kData + "/bad/" + c.file, t);
    REQUIRE_FALSE(r.has_value());
    CHECK_MESSAGE(contains(r.error().message, c.expect), r.error().message);
  }
  auto missing = read_cones(kData + "/bad/nope.txt", t);
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == ErrorCode::kIo);
}

TEST_CASE("io.cones.movingcones_kitten") {
  const std::string dir = std::string(BDFLAT_SHARED_DATA_DIR) + "/movingcones";
  if (!std::filesystem::exists(dir + "/kitten-cones.txt")) {
    MESSAGE("skipped: shared data not found at " << dir);
    return;
  }
  auto m = load_mesh(dir + "/kitten.obj");
  REQUIRE(m.has_value());
  ConeReadOptions o;
  o.one_based = true;
  o.values_are_curvature = true;
  auto raw = read_cones(dir + "/kitten-cones.txt", m->topology, o);
  REQUIRE_FALSE(raw.has_value());  // 6-digit print rounding: residual ~6e-6
  CHECK(contains(raw.error().message, "Gauss-Bonnet violated"));
  o.renormalize = true;
  auto c = read_cones(dir + "/kitten-cones.txt", m->topology, o);
  REQUIRE_MESSAGE(c.has_value(), (c ? "" : c.error().message));
  CHECK(c->num_cones == 16);
  CHECK(c->gauss_bonnet_residual < 1e-12);
  CHECK(c->renormalized_by > 1e-7);
  CHECK(c->renormalized_by < 1e-4);
}

// The traps of a newcomer (issue 16): a convention mistake is named in the message with the
// option that fixes it, and the convention applied is described in CLI words.
TEST_CASE("io.cones.convention_hints_name_the_option") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  // 1-based indices read as 0-based: index 4 is out of range, and the hint says why.
  const std::string one_based =
      "1 3.14159265358979\n2 3.14159265358979\n3 3.14159265358979\n"
      "4 3.14159265358979\n";
  const std::string e1 = parse_err(one_based, t);
  CHECK(contains(e1, "vertex index 4 out of range"));
  CHECK(contains(e1, "never 0 and reach 4, the vertex count"));
  CHECK(contains(e1, "add --cones-one-based"));
  ConeReadOptions ob;
  ob.one_based = true;
  const ConeTargets c1 = parse_ok(one_based, t, ob);
  CHECK(c1.warnings.empty());
  CHECK(describe_convention(c1) ==
        "sparse '<vertex> <value>' lines, 1-based indices (--cones-one-based), values are "
        "angles (radians)");
  CHECK(c1.source_line[3] == 4);
  // The other way round: index 0 with --cones-one-based.
  CHECK(contains(parse_err("0 3\n", t, ob), "drop --cones-one-based"));
  // Curvatures read as angles: all negative, so no angle; the hint names --cones-curvature.
  const std::string e2 = parse_err("0 -1.5\n1 -1.5\n", t);
  CHECK(contains(e2, "must be positive"));
  CHECK(contains(e2, "all 2 values are negative or above 2pi"));
  CHECK(contains(e2, "add --cones-curvature"));
  // Angles in degrees (all > 2pi): Gauss-Bonnet fails and the same hint is given.
  CHECK(contains(parse_err("0 180\n1 180\n2 180\n3 180\n", t), "add --cones-curvature"));
  // Mixed signs are ordinary curvatures: no hint.
  ConeReadOptions curv;
  curv.values_are_curvature = true;
  const ConeTargets c2 = parse_ok(
      "0 4.71238898038469\n1 -1.5707963267948966\n"
      "2 4.71238898038469\n3 4.71238898038469\n",
      t, curv);
  CHECK(c2.warnings.empty());
  CHECK(contains(describe_convention(c2), "0-based indices, values are curvatures"));
  const ConeTargets th = parse_ok(
      "3.14159265358979\n3.14159265358979\n3.14159265358979\n"
      "3.14159265358979\n",
      t);
  CHECK(describe_convention(th) ==
        "Th_hat (one value per vertex, file order), values are angles (radians)");
  CHECK(first_cones(th, t, 2) == std::vector<mesh::Index>{0, 1});
  CHECK(angle_text(1.5 * M_PI) == "270 deg = 1.5 pi");
}

TEST_CASE("io.cones.messages_name_cli_options_not_cpp_fields") {
  const mesh::Topology t = topo_of("tetrahedron.obj");
  const std::string e = parse_err("0 3.14159\n1 3.14159\n2 3.14159\n3 3.14159\n", t);
  CHECK(contains(e, "--cones-renormalize"));
  CHECK(contains(e, "must sum to 2pi*chi = 12.566370614359172"));
  CHECK_FALSE(contains(e, "ConeReadOptions"));
  CHECK_FALSE(contains(e, "::"));
}

TEST_CASE("io.cones.flat_targets_explains_gauss_bonnet") {
  auto sphere = flat_targets(topo_of("cube.obj"));
  REQUIRE_FALSE(sphere.has_value());
  const std::string& m = sphere.error().message;
  CHECK(contains(m, "a sphere, chi = 2"));
  CHECK(contains(m, "must sum to 2pi*chi = 4pi (12.5664)"));
  CHECK(contains(m, "8 cones of angle 3pi/2"));
  CHECK(contains(m, "--cones FILE"));
  CHECK(flat_targets(topo_of("torus.obj")).has_value());  // a torus needs no cones
}

}  // namespace
}  // namespace bdflat::io
