// Mesh readers: the same mesh in OBJ / OFF / ASCII PLY / binary LE / binary BE PLY
// reads identically, OBJ corner forms and negative indices, and one test per file in
// tests/data/bad/ checking the message names the file, the line and the problem.
#include "io/read_mesh.h"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

#include "mesh/topology_checks.h"
#include "support/test_data.h"

namespace bdflat::io {
namespace {

using test::kData;

mesh::Mesh read_ok(const std::string& path) {
  auto m = read_mesh(path);
  REQUIRE_MESSAGE(m.has_value(), (m.has_value() ? std::string() : m.error().message));
  return std::move(m).value();
}

LoadedMesh load_ok(const std::string& path) {
  auto m = load_mesh(path);
  REQUIRE_MESSAGE(m.has_value(), (m.has_value() ? std::string() : m.error().message));
  CHECK(mesh::check_topology_invariants(m->topology).has_value());
  return std::move(m).value();
}

// The error message of reading+validating `path` (which must fail).
std::string load_error(const std::string& path) {
  auto m = load_mesh(path);
  REQUIRE_FALSE(m.has_value());
  const std::string& msg = m.error().message;
  CHECK_MESSAGE(msg.find(path) == 0, msg);  // starts with the file name
  return msg;
}

using test::contains;

TEST_CASE("io.read_mesh.tetrahedron_obj") {
  const mesh::Mesh m = read_ok(kData + "/tetrahedron.obj");
  REQUIRE(m.num_vertices() == 4);
  REQUIRE(m.num_faces() == 4);
  CHECK(m.faces[0] == mesh::Tri{0, 2, 1});
  CHECK(m.faces[3] == mesh::Tri{1, 2, 3});
  CHECK(m.positions[3] == mesh::Vec3{0, 0, 1});
  CHECK(m.uvs.empty());
  CHECK(m.source == kData + "/tetrahedron.obj");
  CHECK(load_ok(kData + "/tetrahedron.obj").topology.euler_characteristic() == 2);
}

TEST_CASE("io.read_mesh.same_mesh_in_every_format") {
  const mesh::Mesh ref = read_ok(kData + "/cube_grid.obj");
  CHECK(ref.num_vertices() == 56);
  CHECK(ref.num_faces() == 108);
  for (const char* name :
       {"cube_grid.off", "cube_grid.ply", "cube_grid_le.ply", "cube_grid_be.ply"}) {
    INFO(name);
    const mesh::Mesh m = read_ok(kData + "/" + name);
    CHECK(m.positions == ref.positions);  // %.17g text and binary doubles round-trip exactly
    CHECK(m.faces == ref.faces);
  }
  const LoadedMesh lm = load_ok(kData + "/cube_grid_be.ply");
  CHECK(lm.topology.genus() == 0);
  CHECK(lm.topology.num_edges == 162);
}

TEST_CASE("io.read_mesh.known_topologies") {
  struct Case {
    const char* file;
    mesh::Index chi, genus, loops;
  };
  for (const Case& c :
       {Case{"octahedron.off", 2, 0, 0}, Case{"grid_disk.obj", 1, 0, 1}, Case{"torus.obj", 0, 1, 0},
        Case{"cube.obj", 2, 0, 0}, Case{"torus2.obj", 0, 1, 0}}) {
    INFO(c.file);
    const LoadedMesh lm = load_ok(kData + "/" + c.file);
    CHECK(lm.topology.euler_characteristic() == c.chi);
    CHECK(lm.topology.genus() == c.genus);
    CHECK(lm.topology.boundary_loops.size() == static_cast<size_t>(c.loops));
  }
}

TEST_CASE("io.read_mesh.obj_corner_forms") {
  const std::string text =
      "# corner forms\nmtllib x.mtl\no thing\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvn 0 0 1\ns 1\nusemtl m\n"
      "f 1/1/1 2/2/1 3/3/1\nf -3/-3 4/4 -2/-2\n";
  auto m = parse_obj(text, "mem.obj");
  REQUIRE(m.has_value());
  CHECK(m->faces[1] == mesh::Tri{1, 3, 2});
  REQUIRE(m->face_uvs.size() == 2);
  CHECK(m->face_uvs[1] == mesh::Tri{1, 3, 2});
  CHECK(m->uvs[3] == mesh::Vec2{1, 1});
  CHECK(m->warnings.empty());
  auto n = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\r\n", "mem.obj");
  REQUIRE(n.has_value());
  CHECK(n->faces[0] == mesh::Tri{0, 1, 2});
  CHECK(n->face_uvs.empty());
}

TEST_CASE("io.read_mesh.obj_errors_from_text") {
  auto err = [](const std::string& text) {
    auto m = parse_obj(text, "mem.obj");
    REQUIRE_FALSE(m.has_value());
    CHECK(m.error().code == ErrorCode::kParse);
    return m.error().message;
  };
  CHECK(contains(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n"),
                 "mem.obj:5: face gives texture indices"));
  CHECK(contains(err("v 0 0 0\nv 1 0 x\n"), "mem.obj:2: non-numeric coordinate 'x'"));
  CHECK(contains(err("v 0 0\n"), "mem.obj:1: vertex needs 3 coordinates"));
  CHECK(
      contains(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "mem.obj:4: invalid vertex index '0'"));
  CHECK(contains(err("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n"),
                 "mem.obj:4: vertex index 0 out of range"));
  CHECK(contains(err("v 0 0 inf\n"), "NaN/Inf coordinate"));
}

TEST_CASE("io.read_mesh.ply_variants_from_text") {
  const std::string head =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float32 x\r\nproperty int y\r\n"
      "property uchar z\r\nelement face 1\r\nproperty list int uint8 "
      "vertex_index\r\nend_header\r\n";
  auto m = parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "mem.ply");
  REQUIRE_MESSAGE(m.has_value(), (m ? "" : m.error().message));
  CHECK(m->positions[1] == mesh::Vec3{1, 0, 0});
  CHECK(m->faces[0] == mesh::Tri{0, 1, 2});
  auto bad = parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "mem.ply");
  REQUIRE_FALSE(bad.has_value());
  CHECK(contains(bad.error().message, "face 0: vertex index 3 out of range [0, 3)"));
  auto extra = parse_ply(head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n5\n", "mem.ply");
  REQUIRE_FALSE(extra.has_value());
  CHECK_MESSAGE(contains(extra.error().message, "mem.ply:14: extra data"), extra.error().message);
  auto nonnum = parse_ply(head + "0 0 0\n1 a 0\n", "mem.ply");
  REQUIRE_FALSE(nonnum.has_value());
  CHECK(contains(nonnum.error().message, "mem.ply:11: element 'vertex' 1: non-numeric"));
  auto nohdr =
      parse_ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty foo x\nend_header\n", "mem.ply");
  REQUIRE_FALSE(nohdr.has_value());
  CHECK(contains(nohdr.error().message, "mem.ply:4: unknown property type 'foo'"));
}

TEST_CASE("io.read_mesh.bad_files") {
  struct Case {
    const char* file;
    const char* expect;
  };
  const Case cases[] = {
      {"polygon_face.obj", "polygon_face.obj:6: polygon face with 4 vertices"},
      {"polygon_face.ply", "face 0: polygon face with 4 vertices"},
      {"nonmanifold_edge.obj",
       "nonmanifold_edge.obj:10: non-manifold edge (0, 1): shared by 3 faces"},
      {"nonmanifold_vertex.obj", "nonmanifold_vertex.obj:2: non-manifold vertex 0"},
      {"inconsistent_orientation.obj",
       "inconsistent_orientation.obj:8: inconsistent orientation: edge (1, 2)"},
      {"moebius.obj", "moebius.obj:25: inconsistent orientation"},
      {"zero_area.obj", "zero_area.obj:6: face 1 (vertices 0, 3, 1) has zero area"},
      {"repeated_triangle.obj", "repeated_triangle.obj:58: duplicate triangle: face 5"},
      {"nan_coordinate.obj", "nan_coordinate.obj:2: vertex 2 has a NaN/Inf coordinate 'nan'"},
      {"index_out_of_range.obj",
       "index_out_of_range.obj:8: vertex index 10 out of range (the file has 4 vertices)"},
      {"empty.obj", "empty.obj: empty mesh"},
      {"truncated.obj", "truncated.obj:165: face with 2 vertices (need 3) (file truncated?"},
      {"truncated.off", "unexpected end of file (truncated): expected 56 vertices, got"},
      {"truncated.ply", "byte offset 4048: element 'face' 97: unexpected end of file (truncated)"},
      {"non_numeric.off", "non_numeric.off:4: non-numeric coordinate 'zero'"},
  };
  for (const Case& c : cases) {
    const std::string path = kData + "/bad/" + c.file;
    const std::string msg = load_error(path);
    CHECK_MESSAGE(contains(msg, c.expect), std::string(c.file) << ": " << msg);
  }
}

TEST_CASE("io.read_mesh.topology_errors_name_the_line_in_every_text_format") {
  // The same non-manifold edge in OBJ, OFF and ASCII PLY: the line of the third face.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
      "f 1 2 3\nf 2 1 4\n# comment\nf 1 2 5\n";
  const std::string off =
      "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n\n3 0 1 4\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  struct Case {
    std::string name, text, where;
  };
  for (const Case& c : {Case{"bdflat_nm.obj", obj, ":9: non-manifold edge"},
                        Case{"bdflat_nm.off", off, ":11: non-manifold edge"},
                        Case{"bdflat_nm.ply", ply, ":17: non-manifold edge"}}) {
    const std::string path = (dir / c.name).string();
    { std::ofstream(path) << c.text; }
    const std::string msg = load_error(path);
    CHECK_MESSAGE(contains(msg, path + c.where), msg);
    std::filesystem::remove(path);
  }
  // Binary PLY has no lines: the message names the face instead.
  CHECK(contains(load_error(kData + "/bad/truncated.ply"), "byte offset"));
}

// A UTF-8 byte order mark before the first line (Windows editors) is skipped in every text
// format: before, OBJ took "\xEF\xBB\xBFv" for an unknown keyword and silently dropped
// the first vertex, shifting every face by one.
TEST_CASE("io.read_mesh.utf8_byte_order_mark_is_skipped") {
  const std::string bom = "\xEF\xBB\xBF";
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string tet = kData + "/tetrahedron.obj";
  auto plain = read_mesh(tet);
  REQUIRE(plain.has_value());
  std::ifstream in(tet, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string obj = (dir / "bdflat_bom.obj").string();
  { std::ofstream(obj, std::ios::binary) << bom << text; }
  auto m = read_mesh(obj);
  REQUIRE(m.has_value());
  CHECK(m->positions == plain->positions);
  CHECK(m->faces == plain->faces);
  const std::string off = (dir / "bdflat_bom.off").string();
  { std::ofstream(off, std::ios::binary) << bom << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"; }
  auto o = read_mesh(off);
  CHECK_MESSAGE(o.has_value(), (o ? "" : o.error().message));
  std::filesystem::remove(obj);
  std::filesystem::remove(off);
}

// Lone "\r" line ends (classic Mac OS) count as lines like "\n" and "\r\n": before, the
// whole file was one "v" line ("empty mesh: no faces (1 vertices)").
TEST_CASE("io.read_mesh.carriage_return_line_ends") {
  for (const char* eol : {"\n", "\r\n", "\r"}) {
    const std::string e = eol;
    CAPTURE(e.size());
    auto m = parse_obj("v 0 0 0" + e + "v 1 0 0" + e + "v 0 1 0" + e + "f 1 2 3" + e, "mem.obj");
    REQUIRE(m.has_value());
    CHECK(m->num_vertices() == 3);
    CHECK(m->num_faces() == 1);
    auto bad = parse_obj("v 0 0 0" + e + "v 1 0 0" + e + "v x 1 0" + e, "mem.obj");
    REQUIRE_FALSE(bad.has_value());
    CHECK_MESSAGE(contains(bad.error().message, "mem.obj:3:"), bad.error().message);
  }
}

// Every line number agrees with that split, for an error on line 3 of each line end: the
// last-line note ("file truncated?" was added after a lone "\r"), the NUL-byte check and the
// ASCII PLY body (both counted "\n" only: a CR-only file was all line 1, or the header's end).
TEST_CASE("io.read_mesh.carriage_return_line_numbers") {
  for (const char* eol : {"\n", "\r\n", "\r"}) {
    const std::string e = eol;
    CAPTURE(e.size());
    const std::string two = "v 0 0 0" + e + "v 1 0 0" + e;
    auto last = parse_obj(two + "f 1 2" + e, "mem.obj");
    REQUIRE_FALSE(last.has_value());
    CHECK_MESSAGE(contains(last.error().message, "mem.obj:3: face with 2 vertices"),
                  last.error().message);
    CHECK_FALSE(contains(last.error().message, "truncated"));
    auto cut = parse_obj(two + "f 1 2", "mem.obj");  // no line break at the end: truncated
    REQUIRE_FALSE(cut.has_value());
    CHECK(contains(cut.error().message, "mem.obj:3: face with 2 vertices (need 3) (file trunc"));
    auto nul = parse_obj(two + "v 0 1 " + '\0' + e, "mem.obj");
    REQUIRE_FALSE(nul.has_value());
    CHECK_MESSAGE(contains(nul.error().message, "mem.obj:3: binary data (NUL byte)"),
                  nul.error().message);
    const std::string ply = "ply" + e + "format ascii 1.0" + e + "element vertex 3" + e +
                            "property float x" + e + "property float y" + e + "property float z" +
                            e + "end_header" + e;  // 7 lines
    auto body = parse_ply(ply + "0 0 0" + e + "1 0 0" + e + "0 x 0" + e, "mem.ply");
    REQUIRE_FALSE(body.has_value());
    CHECK_MESSAGE(contains(body.error().message, "mem.ply:10: element 'vertex' 2: non-numeric"),
                  body.error().message);
    auto header = parse_ply("ply" + e + "format ascii 1.0" + e + "bogus" + e, "mem.ply");
    REQUIRE_FALSE(header.has_value());
    CHECK(contains(header.error().message, "mem.ply:3: unknown PLY header line 'bogus'"));
  }
}

TEST_CASE("io.read_mesh.io_errors") {
  auto missing = read_mesh(kData + "/does_not_exist.obj");
  REQUIRE_FALSE(missing.has_value());
  CHECK(missing.error().code == ErrorCode::kIo);
  auto ext = read_mesh(kData + "/cube_grid_Th_hat");
  REQUIRE_FALSE(ext.has_value());
  CHECK(ext.error().code == ErrorCode::kInvalidArgument);
}

TEST_CASE("io.read_mesh.unreferenced_vertex_warning") {
  auto m = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n", "mem.obj");
  REQUIRE(m.has_value());
  std::vector<std::string> w;
  auto t = mesh::build_topology(*m, &w);
  REQUIRE(t.has_value());
  CHECK(t->vertex_referenced[3] == 0);
  REQUIRE(w.size() == 1);
}

TEST_CASE("io.read_mesh.large_shared_meshes") {
  const std::string dir = BDFLAT_SHARED_DATA_DIR;
  if (!std::filesystem::exists(dir + "/common-3d-test-models/igea_triangles.ply")) {
    MESSAGE("skipped: shared data not found at " << dir);
    return;
  }
  const LoadedMesh igea = load_ok(dir + "/common-3d-test-models/igea_triangles.ply");
  CHECK(igea.mesh.num_vertices() == 134345);
  CHECK(igea.mesh.num_faces() == 268686);
  CHECK(igea.topology.genus() == 0);
  CHECK(igea.topology.boundary_loops.empty());
  const LoadedMesh horse = load_ok(dir + "/common-3d-test-models/horse.ply");  // skips normals
  CHECK(horse.mesh.num_faces() == 96966);
  CHECK(horse.topology.euler_characteristic() == 2);
}

}  // namespace
}  // namespace bdflat::io

namespace bdflat::io {
namespace {

TEST_CASE("io.read_mesh.triangulate_polygons") {
  ReadOptions opt;
  opt.triangulate_polygons = true;
  auto obj = parse_obj(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n",
      "mem.obj", opt);
  REQUIRE(obj.has_value());
  CHECK(obj->faces == std::vector<mesh::Tri>{{0, 1, 2}, {0, 2, 3}});
  CHECK(obj->face_uvs == std::vector<mesh::Tri>{{0, 1, 2}, {0, 2, 3}});
  REQUIRE(obj->warnings.size() == 1);
  CHECK(obj->warnings[0] == "mem.obj: 1 polygon faces (up to 4 vertices) were fan-triangulated");
  auto off =
      parse_off("OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0.5 1.5 0\n0 1 0\n5 0 1 2 3 4\n", "mem.off", opt);
  REQUIRE(off.has_value());
  CHECK(off->faces == std::vector<mesh::Tri>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}});
  auto ply = read_mesh(kData + "/bad/polygon_face.ply", opt);
  REQUIRE(ply.has_value());
  CHECK(ply->faces.size() == 2);
  // The default stays strict, with its own error code in every reader (the CLI names
  // --triangulate from it).
  auto code = [](const Expected<mesh::Mesh>& r) {
    REQUIRE_FALSE(r.has_value());
    return r.error().code;
  };
  CHECK(code(read_mesh(kData + "/bad/polygon_face.ply")) == ErrorCode::kPolygonFace);
  CHECK(code(read_mesh(kData + "/bad/polygon_face.obj")) == ErrorCode::kPolygonFace);
  CHECK(code(parse_off("OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", "mem.off")) ==
        ErrorCode::kPolygonFace);
  // A face with too few vertices is a parse error, not a polygon.
  CHECK(code(parse_off("OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n2 0 1\n", "mem.off")) ==
        ErrorCode::kParse);
}

TEST_CASE("io.read_mesh.halftunnel_quads") {
  const std::string path =
      std::string(BDFLAT_SHARED_DATA_DIR) + "/libigl-tutorial-data/halftunnel.off";
  if (!std::filesystem::exists(path)) {
    MESSAGE("skipped: shared data not found at " << path);
    return;
  }
  CHECK(contains(load_error(path), "halftunnel.off:834: polygon face with 4 vertices"));
  ReadOptions opt;
  opt.triangulate_polygons = true;
  auto lm = load_mesh(path, opt);
  REQUIRE_MESSAGE(lm.has_value(), (lm ? "" : lm.error().message));
  CHECK(lm->mesh.num_faces() == 1568);
  CHECK(lm->topology.boundary_loops.size() == 3);
  CHECK(lm->topology.genus() == 0);
}

}  // namespace
}  // namespace bdflat::io

namespace bdflat::io {
namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_CASE("io.read_mesh.every_truncation_is_an_error") {
  for (const char* name :
       {"cube_grid_le.ply", "cube_grid_be.ply", "cube_grid.ply", "cube_grid.off"}) {
    INFO(name);
    const std::string bytes = file_bytes(kData + "/" + name);
    const bool ply = std::string(name).find(".ply") != std::string::npos;
    size_t failures = 0, tried = 0;
    for (size_t n = 0; n + 1 < bytes.size(); n += 3) {
      const std::string_view prefix(bytes.data(), n);
      auto m = ply ? parse_ply(prefix, "cut") : parse_off(prefix, "cut");
      ++tried;
      failures += m.has_value() ? 0 : 1;
      if (!m.has_value()) CHECK(m.error().code == ErrorCode::kParse);
    }
    CHECK(failures == tried);  // no prefix of a valid file parses as a (smaller) mesh
  }
}

TEST_CASE("io.read_mesh.random_byte_corruption_never_crashes") {
  const std::string bytes = file_bytes(kData + "/cube_grid_le.ply");
  const unsigned seed = 7;
  std::mt19937 rng(seed);
  INFO("seed " << seed);
  size_t parsed = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = bytes;
    for (int k = 0; k < 4; ++k) b[rng() % b.size()] = static_cast<char>(rng() & 0xff);
    auto m = parse_ply(b, "corrupt");
    if (m.has_value()) {
      ++parsed;
      for (const mesh::Tri& t : m->faces) {
        for (mesh::Index v : t) CHECK((v >= 0 && v < m->num_vertices()));
      }
    }
  }
  MESSAGE(parsed << " of 300 corrupted files still parsed (indices checked)");
}

}  // namespace
}  // namespace bdflat::io
