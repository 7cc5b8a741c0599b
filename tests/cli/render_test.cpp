// `bdflat render` end to end: pictures of param outputs (a closed model with cones and a
// disk), the per-face distortion read back from the UV OBJ equal to param's own report, and
// errors for bad inputs.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using namespace bdflat::cli_test;  // kExe, kData, scratch_dir, slurp, run

// param MESH (+ cones) -> UV OBJ and report; then render --json for both measures and
// compare with the report's distortion statistics.
void render_matches_report(const std::string& mesh,
                           const std::string& cones,
                           const std::string& tag,
                           int expected_cones) {
  const std::string obj = (scratch_dir() / (tag + ".obj")).string();
  const std::string rep = (scratch_dir() / (tag + ".json")).string();
  fs::create_directories(scratch_dir());
  std::string cmd = kExe + " param " + mesh + " -o " + obj + " --report " + rep + " --quiet";
  if (!cones.empty()) cmd += " --cones " + cones;
  REQUIRE(run(cmd) == 0);
  const auto report = nlohmann::json::parse(slurp(rep));
  for (const char* measure : {"sqrt_tau", "k"}) {
    CAPTURE(measure);
    const std::string png = (scratch_dir() / (tag + "_" + measure + ".png")).string();
    std::string out;
    REQUIRE(run(kExe + " render " + obj + " -o " + png + " --measure " + measure + " --json",
                &out) == 0);
    const auto s = nlohmann::json::parse(out);
    CHECK(s["max"].get<double>() ==
          doctest::Approx(report["distortion"][measure]["max"].get<double>()).epsilon(1e-6));
    CHECK(s["mean"].get<double>() ==
          doctest::Approx(report["distortion"][measure]["mean"].get<double>()).epsilon(1e-6));
    CHECK(s["flips"] == 0);
    CHECK(s["cones"] == expected_cones);
    CHECK(s["seam_edges"].get<int>() > 0);
    CHECK(slurp(png).substr(1, 3) == "PNG");
  }
  const std::string svg = (scratch_dir() / (tag + ".svg")).string();
  REQUIRE(run(kExe + " render " + obj + " --mesh " + mesh + " -o " + svg + " --size 600") == 0);
  CHECK(slurp(svg).find("<svg") != std::string::npos);
}

}  // namespace

TEST_CASE("cli.render.closed_model_with_cones") {
  render_matches_report(kData + "/cube.obj", kData + "/cube_Th_hat", "cube", 8);
}

TEST_CASE("cli.render.disk") {
  // A disk without cones needs no cut: no seams, no cones, the boundary only.
  const std::string obj = (scratch_dir() / "disk.obj").string();
  const std::string rep = (scratch_dir() / "disk.json").string();
  fs::create_directories(scratch_dir());
  REQUIRE(run(kExe + " param " + kData + "/grid_disk.obj -o " + obj + " --report " + rep +
              " --quiet") == 0);
  const auto report = nlohmann::json::parse(slurp(rep));
  std::string out;
  REQUIRE(run(kExe + " render " + obj + " -o " + (scratch_dir() / "disk.png").string() + " --json",
              &out) == 0);
  const auto s = nlohmann::json::parse(out);
  CHECK(s["max"].get<double>() ==
        doctest::Approx(report["distortion"]["sqrt_tau"]["max"].get<double>()).epsilon(1e-6));
  CHECK(s["cones"] == 0);
  CHECK(s["seam_edges"] == 0);
}

TEST_CASE("cli.render.errors") {
  std::string log;
  CHECK(run(kExe + " render", &log) == 2);
  CHECK(run(kExe + " render " + kData + "/cube.obj -o x.jpg", &log) == 2);
  CHECK(log.find(".png or .svg") != std::string::npos);
  CHECK(run(kExe + " render " + kData + "/cube.obj -o x.png --measure tau2", &log) == 2);
  // A mesh without vt: a clear error naming the file.
  CHECK(run(kExe + " render " + kData + "/torus.obj -o " + (scratch_dir() / "x.png").string(),
            &log) == 1);
  CHECK(log.find("torus.obj: no UV map") != std::string::npos);
  CHECK(run(kExe + " render /no/such.obj -o " + (scratch_dir() / "x.png").string(), &log) == 1);
  CHECK_FALSE(fs::exists(scratch_dir() / "x.png"));
}
