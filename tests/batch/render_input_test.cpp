// Seams, boundary, cones and flips found from a UV map alone, and the picture files.
#include "render_input.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mesh/topology.h"
#include "render_picture.h"

namespace bdflat::cli {
namespace {

namespace fs = std::filesystem;
const double kPi = std::acos(-1.0);

// A fan of 4 triangles around interior vertex 0 (ring 1..4, a square pyramid seen from
// above), laid out in UV with corner angles 3pi/8 at the centre: a cone of 3pi/2, cut along
// the edge 0-1 (vertex 1 has two vt: at angle 0 and at 3pi/2).
RenderInput fan(bool flip_one) {
  RenderInput in;
  mesh::Mesh& m = in.mesh;
  m.positions = {{0, 0, 0.5}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  m.uvs.push_back({0, 0});
  for (int i = 0; i <= 4; ++i) {
    const double a = i * 3 * kPi / 8;
    m.uvs.push_back({std::cos(a), std::sin(a)});  // vt 1..5; vt 5 is vertex 1 again
  }
  m.face_uvs = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  if (flip_one) m.uvs[2] = {2.0, -0.5};  // vt of vertex 2 moves across: face 0 flips
  auto topo = mesh::build_topology(m);
  REQUIRE(topo);
  in.topology = *topo;
  in.distortion = mesh_distortion(m);
  find_seams_and_cones(&in);
  return in;
}

TEST_CASE("render.input.seams_cones_boundary") {
  const RenderInput in = fan(false);
  CHECK(in.num_seam_edges == 1);
  CHECK(in.seam_halfedges.size() == 2);      // both sides of edge 0-1
  CHECK(in.boundary_halfedges.size() == 4);  // the ring
  REQUIRE(in.cones.size() == 1);
  CHECK(in.cones[0].vertex == 0);
  CHECK(in.cones[0].angle == doctest::Approx(3 * kPi / 2));
  CHECK(in.num_flips == 0);
  CHECK(fan(true).num_flips >= 1);
}

TEST_CASE("render.picture.png_svg_and_errors") {
  const RenderInput in = fan(false);
  const fs::path dir =
      fs::temp_directory_path() / ("bdflat_render_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  RenderSettings s;
  s.size_px = 400;
  s.title = "fan";
  auto png = render_picture(in, s, (dir / "fan.png").string());
  REQUIRE(png);
  CHECK(png->faces == 4);
  CHECK(png->cones == 1);
  CHECK(png->seam_edges == 1);
  std::ifstream f(dir / "fan.png", std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  CHECK(std::string(sig + 1, 3) == "PNG");
  auto svg = render_picture(in, s, (dir / "fan.svg").string());
  REQUIRE(svg);
  std::ifstream g(dir / "fan.svg");
  std::string head(200, '\0');
  g.read(head.data(), 200);
  CHECK(head.find("<svg") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "fan.svg.tmp"));
  // Unknown extension, bad size, unwritable folder: errors, nothing left behind.
  CHECK_FALSE(render_picture(in, s, (dir / "fan.jpg").string()));
  s.size_px = 10;
  CHECK_FALSE(render_picture(in, s, (dir / "small.png").string()));
  s.size_px = 400;
  auto bad = render_picture(in, s, (dir / "no_such_dir" / "x.png").string());
  CHECK_FALSE(bad);
  if (!bad) CHECK(bad.error().code == ErrorCode::kIo);
  fs::remove_all(dir);
}

TEST_CASE("render.picture.sliver_triangle") {
  // A 3D sliver (height 1e-10) with a proper UV triangle: its screen -> UV map is far beyond
  // Cairo's fixed-point range; it is drawn flat instead of failing the whole picture.
  RenderInput in;
  in.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-10, 0}};
  in.mesh.faces = {{0, 1, 2}};
  in.mesh.uvs = {{0, 0}, {1, 0}, {0.5, 0.8}};
  in.mesh.face_uvs = {{0, 1, 2}};
  auto topo = mesh::build_topology(in.mesh);
  REQUIRE(topo);
  in.topology = *topo;
  in.distortion = mesh_distortion(in.mesh);
  find_seams_and_cones(&in);
  const fs::path png =
      fs::temp_directory_path() / ("bdflat_render_sliver_" + std::to_string(::getpid()) + ".png");
  RenderSettings s;
  s.size_px = 400;
  auto r = render_picture(in, s, png.string());
  CHECK(r);
  CHECK(fs::exists(png));
  fs::remove(png);
}

}  // namespace
}  // namespace bdflat::cli
