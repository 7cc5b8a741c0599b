// `bdflat info` end to end: runs the real executable (BDFLAT_EXE) on tests/data,
// checks the JSON statistics, the exit codes, and that every malformed input in
// tests/data/bad/ gives one stderr line "bdflat info: <file>...: <what>".
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/cli_support.h"

namespace {

using namespace bdflat::cli_test;  // kData, slurp

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

RunResult run_info(const std::string& args) {
  static int counter = 0;
  const std::string base =
      "/tmp/bdflat_info_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string cmd =
      std::string("'") + BDFLAT_EXE + "' info " + args + " >" + base + ".out 2>" + base + ".err";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return r;
}

bool contains(const std::string& s, const std::string& sub) {
  return s.find(sub) != std::string::npos;
}

TEST_CASE("cli.info.json_statistics") {
  const RunResult r =
      run_info(kData + "/cube_grid.obj --cones " + kData + "/cube_grid_Th_hat --json");
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["vertices"] == 56);
  CHECK(j["edges"] == 162);
  CHECK(j["faces"] == 108);
  CHECK(j["genus"] == 0);
  CHECK(j["euler_characteristic"] == 2);
  CHECK(j["boundary_loops"] == 0);
  CHECK(j["min_corner_angle_deg"].get<double>() == doctest::Approx(45.0));
  CHECK(j["cones"]["count"] == 8);
  CHECK(j["cones"]["min_angle"].get<double>() == doctest::Approx(1.5 * M_PI));
  CHECK(j["cones"]["gauss_bonnet_residual"].get<double>() < 1e-12);
}

TEST_CASE("cli.info.text_and_topologies") {
  const RunResult t = run_info(kData + "/torus.obj");
  REQUIRE(t.exit_code == 0);
  CHECK(contains(t.out, "genus                 1"));
  const RunResult d = run_info(kData + "/grid_disk.obj --json");
  REQUIRE(d.exit_code == 0);
  CHECK(nlohmann::json::parse(d.out)["boundary_loops"] == 1);
  const RunResult p = run_info(kData + "/cube_grid_be.ply --json");
  REQUIRE(p.exit_code == 0);
  CHECK(nlohmann::json::parse(p.out)["faces"] == 108);
}

TEST_CASE("cli.info.version_and_usage") {
  const RunResult v = run_info("--version");
  CHECK(v.exit_code == 0);
  CHECK(contains(v.out, "bdflat 0.1.0"));
  CHECK(contains(v.out, "BLAS: "));
  CHECK(run_info("--help").exit_code == 0);
  CHECK(run_info("").exit_code == 2);
  CHECK(run_info(kData + "/tetrahedron.obj --bogus").exit_code == 2);
  CHECK(run_info(kData + "/tetrahedron.obj --cones-one-based").exit_code == 2);
  CHECK(run_info(kData + "/tetrahedron.obj --cones x --cones-format nope").exit_code == 2);
}

TEST_CASE("cli.info.bad_inputs_exit_nonzero") {
  struct Case {
    std::string args;
    std::string file;  // named first in the message
    std::string expect;
  };
  const std::string bad = kData + "/bad/";
  const std::string tet = kData + "/tetrahedron.obj";
  const Case cases[] = {
      {bad + "polygon_face.obj", bad + "polygon_face.obj:6:", "polygon face with 4 vertices"},
      {bad + "polygon_face.ply", bad + "polygon_face.ply", "polygon face"},
      {bad + "nonmanifold_edge.obj", bad + "nonmanifold_edge.obj", "non-manifold edge (0, 1)"},
      {bad + "nonmanifold_vertex.obj", bad + "nonmanifold_vertex.obj", "non-manifold vertex 0"},
      {bad + "inconsistent_orientation.obj", bad + "inconsistent_orientation.obj",
       "inconsistent orientation"},
      {bad + "moebius.obj", bad + "moebius.obj", "Moebius"},
      {bad + "zero_area.obj", bad + "zero_area.obj", "has zero area"},
      {bad + "repeated_triangle.obj", bad + "repeated_triangle.obj", "duplicate triangle"},
      {bad + "nan_coordinate.obj", bad + "nan_coordinate.obj:2:", "NaN/Inf coordinate"},
      {bad + "index_out_of_range.obj", bad + "index_out_of_range.obj:8:", "out of range"},
      {bad + "empty.obj", bad + "empty.obj", "empty mesh"},
      {bad + "truncated.obj", bad + "truncated.obj:165:", "truncated"},
      {bad + "truncated.off", bad + "truncated.off:", "truncated"},
      {bad + "truncated.ply", bad + "truncated.ply: byte offset", "truncated"},
      {bad + "non_numeric.off", bad + "non_numeric.off:4:", "non-numeric"},
      {tet + " --cones " + bad + "cones_gauss_bonnet.txt", bad + "cones_gauss_bonnet.txt",
       "Gauss-Bonnet violated"},
      {tet + " --cones " + bad + "cones_missing_vertex.txt",
       bad + "cones_missing_vertex.txt:3:", "vertex index 7"},
      {tet + " --cones " + bad + "cones_non_numeric.txt",
       bad + "cones_non_numeric.txt:2:", "non-numeric value"},
      {kData + "/no_such_file.obj", kData + "/no_such_file.obj", "cannot open"},
  };
  for (const Case& c : cases) {
    const RunResult r = run_info(c.args);
    INFO(c.args << " -> [" << r.err << "]");
    CHECK(r.exit_code == 1);
    CHECK(r.out.empty());
    CHECK(r.err.rfind("bdflat info: " + c.file, 0) == 0);
    CHECK(contains(r.err, c.expect));
    CHECK(r.err.find('\n') == r.err.size() - 1);  // exactly one line
  }
}

}  // namespace
