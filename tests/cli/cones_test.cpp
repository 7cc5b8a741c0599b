// `bdflat cones` and `bdflat param --auto-cones` end to end: a closed mesh without cones
// becomes flat and passes /work/shared/tools/verify_uv.py (skipped with a message when
// absent) with the placed cones (--cone-angles placed) or with the optimized angles the
// report gives (the default); the sparse file of `bdflat cones` read back by `param --cones`
// gives the identical output to --cone-angles placed; the report names the cones and the
// stop reason; bad options are usage errors.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using bdflat::cli_test::kData;
using bdflat::cli_test::kExe;
using bdflat::cli_test::kVerify;
using bdflat::cli_test::run;
using bdflat::cli_test::slurp;

using bdflat::cli_test::scratch_file;

bool have_verifier() { return fs::exists(kVerify) && run("python3 --version") == 0; }

// The (vertex, angle) lines of a sparse cone file ('#' comments skipped); a line that does not
// parse fails the test.
std::vector<std::pair<long, double>> sparse_lines(const std::string& text) {
  std::vector<std::pair<long, double>> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    long v = -1;
    double t = 0;
    const bool parsed = static_cast<bool>(ls >> v >> t);
    REQUIRE_MESSAGE(parsed, line);
    out.emplace_back(v, t);
  }
  return out;
}

}  // namespace

TEST_CASE("cli.cones.auto_cones_flat_verified_and_file_round_trip") {
  const std::string mesh = kData + "/cube_grid.obj";
  const std::string cones = scratch_file("cube_grid.cones"), crep = scratch_file("cones.json");
  REQUIRE(run(kExe + " cones " + mesh + " -o " + cones + " --report " + crep) == 0);
  auto cj = nlohmann::json::parse(slurp(crep))["cone_placement"];
  CHECK(cj["num_cones"].get<int>() >= 3);
  CHECK(cj["stop_reason"] == "target_reached");
  CHECK(cj["gauss_bonnet_residual"].get<double>() < 1e-12);

  // --cone-angles placed: the placement's angles are the targets.
  const std::string a = scratch_file("auto.obj"), arep = scratch_file("auto.json");
  REQUIRE(run(kExe + " param " + mesh + " --auto-cones --cone-angles placed -o " + a +
              " --report " + arep + " --quiet") == 0);
  auto j = nlohmann::json::parse(slurp(arep));
  CHECK(j["status"] == "flat");
  CHECK(j["flips"] == 0);
  CHECK(j["cone_placement"]["cones"] == cj["cones"]);
  CHECK(j["cone_placement"]["final_angles"] == cj["cones"]);
  CHECK(j["cone_placement"]["angles"] == "placed");
  CHECK(j["targets"].size() == cj["cones"].size());
  CHECK(j["cone_placement"]["seconds"].get<double>() >= 0);

  // The written cones given back: same targets, byte-identical parametrization.
  const std::string b = scratch_file("given.obj");
  REQUIRE(run(kExe + " param " + mesh + " --cones " + cones + " -o " + b + " --quiet") == 0);
  CHECK(!slurp(a).empty());
  CHECK(slurp(a) == slurp(b));

  // The default, --cone-angles optimized: the same cone vertices with free angles, chosen by
  // V1 with the metric. The report's targets are the map's angles; they keep Gauss-Bonnet
  // (a sphere: total curvature 4pi) and the distortion is no higher than with the placed ones.
  const std::string o = scratch_file("opt.obj"), orep = scratch_file("opt.json");
  const std::string fc = scratch_file("final.cones");
  REQUIRE(run(kExe + " param " + mesh + " --auto-cones -o " + o + " --report " + orep +
              " --save-cones " + fc + " --quiet") == 0);
  auto oj = nlohmann::json::parse(slurp(orep));
  CHECK(oj["status"] == "flat");
  CHECK(oj["cone_placement"]["angles"] == "optimized");
  CHECK(oj["cone_placement"]["cones"] == cj["cones"]);
  const auto& fin = oj["cone_placement"]["final_angles"];
  REQUIRE(fin.size() == cj["cones"].size());
  double curvature = 0;
  for (size_t i = 0; i < fin.size(); ++i) {
    CHECK(fin[i][0] == cj["cones"][i][0]);
    curvature += 2 * M_PI - fin[i][1].get<double>();
  }
  CHECK(curvature == doctest::Approx(4 * M_PI).epsilon(1e-9));
  CHECK(oj["targets"].size() == fin.size());
  // --save-cones: the report's targets, exactly, in the sparse format.
  const auto saved = sparse_lines(slurp(fc));
  REQUIRE(saved.size() == oj["targets"].size());
  for (size_t i = 0; i < saved.size(); ++i) {
    CHECK(saved[i].first == oj["targets"][i]["vertex"].get<long>());
    CHECK(saved[i].second == oj["targets"][i]["angle"].get<double>());
  }
  CHECK(oj["summary"]["max_sqrt_tau"].get<double>() <=
        j["summary"]["max_sqrt_tau"].get<double>() * (1 + 1e-6));

  if (!have_verifier()) {
    MESSAGE("verify_uv.py not found at " << kVerify << ": independent check skipped");
    return;
  }
  CHECK(run("python3 " + kVerify + " " + mesh + " " + a + " --angle-tol 1e-8 --cones " + cones) ==
        0);
  // The optimized map against its own final angles (--save-cones).
  CHECK(run("python3 " + kVerify + " " + mesh + " " + o + " --angle-tol 1e-8 --cones " + fc) == 0);
}

TEST_CASE("cli.cones.quantum_and_max_cones") {
  const std::string mesh = kData + "/cube_grid.obj";
  const std::string cones = scratch_file("q.cones");
  REQUIRE(run(kExe + " cones " + mesh + " -o " + cones + " --cone-quantum pi/2 --cone-sigma 1.2") ==
          0);
  const auto lines = sparse_lines(slurp(cones));
  for (const auto& [v, t] : lines) CHECK(t == doctest::Approx(1.5 * M_PI));  // the cube's corners
  CHECK(lines.size() == 8);
  // A sphere cannot be flattened with 2 cones of positive angle >= pi/4: exit 1, and no file.
  const std::string two = scratch_file("two.cones");
  CHECK(run(kExe + " cones " + mesh + " -o " + two + " --max-cones 2") == 1);
  CHECK(!fs::exists(two));
}

// Given cones plus automatic ones: the given file alone breaks Gauss-Bonnet (one cube
// corner), the placed cones complete it; the given cone keeps its angle exactly.
TEST_CASE("cli.cones.given_cones_are_completed") {
  const std::string mesh = kData + "/cube_grid.obj", given = scratch_file("one.cones");
  {
    std::ofstream f(given);
    f.precision(17);
    f << "0 " << 1.5 * M_PI << "\n";
  }
  const std::string out = scratch_file("given_auto.obj"), rep = scratch_file("given_auto.json");
  REQUIRE(run(kExe + " param " + mesh + " --cones " + given + " --auto-cones -o " + out +
              " --report " + rep + " --quiet") == 0);
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "flat");
  bool has_given = false;
  double curvature = 0;
  for (const auto& t : j["targets"]) {
    curvature += 2 * M_PI - t["angle"].get<double>();
    if (t["vertex"] == 0) has_given = t["angle"].get<double>() == 1.5 * M_PI;
  }
  CHECK(has_given);
  CHECK(curvature == doctest::Approx(4 * M_PI).epsilon(1e-9));
  for (const auto& c : j["cone_placement"]["cones"]) CHECK(c[0] != 0);
  // bdflat cones with the same given file: the written file has the given cone too.
  const std::string cones = scratch_file("given_auto.cones");
  REQUIRE(run(kExe + " cones " + mesh + " --cones " + given + " -o " + cones) == 0);
  CHECK(slurp(cones).find("\n0 4.7123889803846897\n") != std::string::npos);
}

// A cone file that lists the cube's 8 corners as "free": flat, the corners are cones at the
// angles the run chose (--save-cones), Gauss-Bonnet 4pi, verify_uv accepts the map with them.
TEST_CASE("cli.cones.free_vertices_in_a_cone_file") {
  const std::string mesh = kData + "/cube.obj", free_file = scratch_file("free.cones");
  {
    std::ifstream th(kData + "/cube_Th_hat");
    std::ofstream f(free_file);
    double t = 0;
    long v = 0;
    while (th >> t) {
      if (std::abs(t - 2 * M_PI) > 1e-9) f << v << " free\n";
      ++v;
    }
  }
  const std::string out = scratch_file("free.obj"), saved = scratch_file("free_saved.cones");
  std::string log;
  REQUIRE(run(kExe + " param " + mesh + " --cones " + free_file + " -o " + out + " --save-cones " +
                  saved,
              &log) == 0);
  CHECK(log.find("8 free") != std::string::npos);
  const auto cones = sparse_lines(slurp(saved));
  REQUIRE(cones.size() == 8);
  double curvature = 0;
  for (const auto& c : cones) curvature += 2 * M_PI - c.second;
  CHECK(curvature == doctest::Approx(4 * M_PI).epsilon(1e-9));
  if (!have_verifier()) return;
  CHECK(run("python3 " + kVerify + " " + mesh + " " + out + " --angle-tol 1e-8 --cones " + saved) ==
        0);
}

TEST_CASE("cli.cones.usage_errors") {
  const std::string mesh = kData + "/cube_grid.obj", out = scratch_file("u.cones");
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --cone-sigma 0.5") == 2);
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --cone-quantum banana") == 2);
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --cone-quantum 1") == 2);
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --max-cones -1") == 2);
  CHECK(run(kExe + " cones " + mesh) == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out + " --auto-cones --cone-sigma x") == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out + " --auto-cones --cone-angles free") == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out +
            " --auto-cones --cone-quantum pi/2 --cone-angles optimized") == 2);
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --cone-angles placed") == 2);
  CHECK(run(kExe + " cones --help") == 0);
  // --cone-prune: param only, with --auto-cones and optimized angles.
  CHECK(run(kExe + " cones " + mesh + " -o " + out + " --cone-prune") == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out + " --cone-prune") == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out + " --auto-cones --cone-prune --cone-angles " +
            "placed") == 2);
  CHECK(run(kExe + " param " + mesh + " -o " + out + " --auto-cones --cone-prune --cone-quantum " +
            "pi/2") == 2);
}

// --cone-prune: the report's rounds (C <= 2N candidates, then round(C (N/C)^(1/3)), ...), the same
// number of cones as the plain placement, flat and verified against the map's own angles.
TEST_CASE("cli.cones.cone_prune") {
  const std::string mesh = kData + "/cube_grid.obj";
  const std::string o = scratch_file("prune.obj"), rep = scratch_file("prune.json");
  const std::string fc = scratch_file("prune.cones");
  REQUIRE(run(kExe + " param " + mesh + " --auto-cones --cone-prune -o " + o + " --report " + rep +
              " --save-cones " + fc + " --quiet") == 0);
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "flat");
  const auto& cp = j["cone_placement"];
  const auto n = cp["num_cones"].get<size_t>();
  CHECK(cp["cones"].size() == n);
  CHECK(cp["final_angles"].size() == n);
  CHECK(j["targets"].size() <= n);
  const auto& pr = cp["pruning"];
  CHECK(pr["stop"] == "done");
  const auto c = pr["candidates"].get<size_t>();  // 2N, or fewer when they flatten it exactly
  CHECK(c <= 2 * n);
  CHECK(c > n);
  REQUIRE(pr["rounds"].size() >= 2);
  CHECK(pr["rounds"][0]["cones"].get<size_t>() == c);
  CHECK(pr["rounds"][1]["cones"].get<size_t>() ==
        static_cast<size_t>(std::lround(double(c) * std::cbrt(double(n) / double(c)))));
  for (const auto& r : pr["rounds"]) CHECK(r["cones"].get<size_t>() > n);
  if (!have_verifier()) {
    MESSAGE("verify_uv.py not found at " << kVerify << ": independent check skipped");
    return;
  }
  CHECK(run("python3 " + kVerify + " " + mesh + " " + o + " --angle-tol 1e-8 --cones " + fc) == 0);
}
