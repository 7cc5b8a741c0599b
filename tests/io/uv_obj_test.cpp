// write_uv_obj: read-back round trip (exact doubles, order kept), and failures that
// must leave an existing output untouched and no temporary files behind.
#include "io/uv_obj.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/read_mesh.h"

namespace bdflat::io {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t count_files(const fs::path& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("bdflat_uv_obj_test_" + std::to_string(::getpid()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

TEST_CASE("io.uv_obj.round_trip") {
  auto m = read_mesh(std::string(BDFLAT_TEST_DATA_DIR) + "/cube_grid.obj");
  REQUIRE(m.has_value());
  // One UV per corner (a fully cut mesh) with values that need all 17 digits.
  std::vector<mesh::Vec2> uvs;
  std::vector<mesh::Tri> fuv;
  for (mesh::Index f = 0; f < m->num_faces(); ++f) {
    mesh::Tri t{};
    for (size_t c = 0; c < 3; ++c) {
      t[c] = static_cast<mesh::Index>(uvs.size());
      uvs.push_back({1.0 / 3.0 + f * 1e-7, -M_PI * static_cast<double>(c) + 1e-300});
    }
    fuv.push_back(t);
  }
  TempDir dir;
  const std::string out = (dir.path / "out.obj").string();
  REQUIRE(write_uv_obj(out, *m, uvs, fuv).has_value());
  CHECK(count_files(dir.path) == 1);
  auto back = read_mesh(out);
  REQUIRE_MESSAGE(back.has_value(), (back ? "" : back.error().message));
  CHECK(back->positions == m->positions);
  CHECK(back->faces == m->faces);
  CHECK(back->uvs == uvs);
  CHECK(back->face_uvs == fuv);
  CHECK((fs::status(out).permissions() & fs::perms::others_read) != fs::perms::none);
}

TEST_CASE("io.uv_obj.failure_keeps_existing_output") {
  auto m = read_mesh(std::string(BDFLAT_TEST_DATA_DIR) + "/tetrahedron.obj");
  REQUIRE(m.has_value());
  TempDir dir;
  const fs::path out = dir.path / "good.obj";
  { std::ofstream(out) << "previous good output\n"; }
  const std::vector<mesh::Vec2> uvs{{0, 0}, {1, 0}, {0, 1}};
  std::vector<mesh::Tri> fuv(4, mesh::Tri{0, 1, 2});
  SUBCASE("wrong face count") {
    fuv.pop_back();
    const Status s = write_uv_obj(out.string(), *m, uvs, fuv);
    REQUIRE_FALSE(s.has_value());
    CHECK(s.error().code == ErrorCode::kInvalidArgument);
  }
  SUBCASE("uv index out of range") {
    fuv[2][1] = 3;
    const Status s = write_uv_obj(out.string(), *m, uvs, fuv);
    REQUIRE_FALSE(s.has_value());
    CHECK(s.error().message.find("face 2 uv index 3 out of range") != std::string::npos);
  }
  SUBCASE("NaN uv") {
    std::vector<mesh::Vec2> bad = uvs;
    bad[1][0] = std::nan("");
    CHECK_FALSE(write_uv_obj(out.string(), *m, bad, fuv).has_value());
  }
  SUBCASE("target is a directory: rename fails") {
    fs::create_directories(dir.path / "sub.obj" / "x");
    const Status s = write_uv_obj((dir.path / "sub.obj").string(), *m, uvs, fuv);
    REQUIRE_FALSE(s.has_value());
    CHECK(s.error().code == ErrorCode::kIo);
  }
  CHECK(slurp(out) == "previous good output\n");
  CHECK(count_files(dir.path) == 1);  // no temporary left behind
}

TEST_CASE("io.uv_obj.missing_directory") {
  auto m = read_mesh(std::string(BDFLAT_TEST_DATA_DIR) + "/tetrahedron.obj");
  REQUIRE(m.has_value());
  const Status s = write_uv_obj("/nonexistent_dir_bdflat/x.obj", *m, {{0, 0}, {1, 0}, {0, 1}},
                                std::vector<mesh::Tri>(4, mesh::Tri{0, 1, 2}));
  REQUIRE_FALSE(s.has_value());
  CHECK(s.error().code == ErrorCode::kIo);
  CHECK(s.error().message.find("/nonexistent_dir_bdflat/x.obj") == 0);
}

}  // namespace
}  // namespace bdflat::io
