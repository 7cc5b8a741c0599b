// The command line as a newcomer meets it (issue 16): each trap gives a message that says
// what happened and which option to use, with the exit code; help fits a screen; usage
// errors are one line; the cone convention applied is visible on stderr and in the report;
// the report has one summary block; --uv-normalize fits the UVs into [0,1]^2.
#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <system_error>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using namespace bdflat::cli_test;  // kExe, kData, kShared, kVerify, scratch, slurp

// A scratch file name as a string, for the command lines.

struct Run {
  int code = -1;
  std::string out, err;
};

Run run_bdflat(const std::string& args) {
  static int n = 0;
  const std::string base = scratch_file("run" + std::to_string(n++));
  const int st =
      std::system((kExe + " " + args + " > " + base + ".out 2> " + base + ".err").c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(base + ".out"), slurp(base + ".err")};
}

bool has(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

size_t lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST_CASE("cli.newcomer.top_level_help_and_version_go_to_stdout") {
  const Run h = run_bdflat("--help");
  CHECK(h.code == 0);
  CHECK(has(h.out, "param"));
  CHECK(has(h.out, "info"));
  CHECK(has(h.out, "  help     help COMMAND"));
  CHECK(h.err.empty());
  const Run v = run_bdflat("--version");
  CHECK(v.code == 0);
  CHECK(v.out.rfind("bdflat ", 0) == 0);
  const Run u = run_bdflat("nope");
  CHECK(u.code == 2);
  CHECK(lines(u.err) == 1);
  CHECK(has(u.err, "unknown command 'nope' (see 'bdflat --help')"));
  // help is no registered command: `bdflat help help` said "unknown command 'help'".
  for (const char* args : {"help help", "help --help"}) {
    const Run hh = run_bdflat(args);
    INFO(args);
    CHECK(hh.code == 0);
    CHECK(hh.out.rfind("usage: bdflat help [COMMAND]\n", 0) == 0);
    CHECK(hh.err.empty());
  }
}

TEST_CASE("cli.newcomer.help_of_every_command_fits_a_screen") {
  for (const char* cmd : {"param", "info", "socp", "batch", "render", "cones"}) {
    const Run h = run_bdflat(std::string(cmd) + " --help");
    INFO(cmd << ":\n" << h.out);
    CHECK(h.code == 0);
    CHECK(lines(h.out) <= 30);
    std::istringstream in(h.out);
    for (std::string line; std::getline(in, line);) CHECK(line.size() <= 92);
  }
  const Run p = run_bdflat("param --help");
  for (const char* group : {"Inputs\n", "Outputs\n", "Variant and bounds\n", "Limits\n"}) {
    CHECK(has(p.out, group));
  }
  CHECK(has(p.out, "v4 min max |eta| (sigma_b >= 1)"));  // each variant's built-in bounds
  CHECK(has(p.out, "v5 closest to --reference"));
  CHECK(has(p.out, "(default: none)"));      // --time-limit says its default
  CHECK_FALSE(has(p.out, "--stall-steps"));  // expert options only under --help-all
  const Run all = run_bdflat("param --help-all");
  CHECK(all.code == 0);
  CHECK(has(all.out, "--stall-steps"));
  CHECK(has(all.out, "--min-change-below"));
  CHECK(has(all.out, "--cones-tolerance X"));
}

TEST_CASE("cli.newcomer.usage_errors_are_one_line_with_a_hint") {
  const std::string cube = kData + "/cube.obj", cbf = kData + "/cbf/minimal.cbf";
  const std::string batch = "batch " + cube + " --out " + scratch_file("newcomer_batch") + " ";
  struct Case {
    std::string args, expect;
  };
  const Case cases[] = {
      {"param " + cube, "bdflat param: -o OUT.obj is required (see 'bdflat param --help')"},
      {"param -o x.obj", "bdflat param: missing MESH (see 'bdflat param --help')"},
      {"param " + cube + " -o x.obj --bogus", "bdflat param: unknown option --bogus (see"},
      {"param " + cube + " -o x.obj --variant v9", "--variant must be v1, v2, v3, v4 or v5"},
      {"param " + cube + " -o x.obj --cones-format th_hat", "--cones-format needs --cones FILE"},
      {"param " + cube + " -o x.obj --stall-fraction 1", "--stall-fraction must be in (0, 1)"},
      {"param " + cube + " -o x.obj --endgame-stall-steps -1", "--stall-steps must be >= 0"},
      {"param " + cube + " -o x.obj --proximal-weight -1",
       "--proximal-weight must be >= 0 and finite"},
      {"info " + cube + " --bogus",
       "bdflat info: unknown option --bogus (see 'bdflat info --help')"},
      {"socp", "bdflat socp: expected exactly one FILE.cbf (see 'bdflat socp --help')"},
      {"batch --bogus", "bdflat batch: unknown option --bogus (see 'bdflat batch --help')"},
      {"render x.obj", "bdflat render: -o FILE.png|FILE.svg is required (see"},
      {"cones " + cube, "bdflat cones: -o CONES is required (see 'bdflat cones --help')"},
      // validate() messages name the settings fields; the CLI says the option typed
      // (ipm::Settings.max_iter, scp.least_change_max_energy_growth, time_limit_s, size_px, ...)
      {"socp " + cbf + " --max-iter 0", "bdflat socp: --max-iter must be >= 1"},
      {"socp " + cbf + " --threads -1", "bdflat socp: --threads must be >= 0"},
      {"param " + cube + " -o x.obj --least-change-max-energy-growth 0",
       "bdflat param: --least-change-max-energy-growth must be > 0"},
      {"param " + cube + " -o x.obj --auto-cones --cone-sigma 1",
       "bdflat param: --cone-sigma must be finite and > 1 (see"},
      {"cones " + cube + " -o x.txt --cone-quantum 1", "bdflat cones: --cone-quantum must be 0 or"},
      {batch + "--jobs 0", "bdflat batch: --jobs must be in [1, 1024]"},
      {batch + "--threads 0", "bdflat batch: --threads must be >= 1"},
      {batch + "--time-limit 0", "bdflat batch: --time-limit must be > 0"},
      {batch + "--kill-grace -1", "bdflat batch: --kill-grace must be >= 0"},
      {batch + "--thumbnail-size 10", "bdflat batch: --thumbnail-size must be in [200, 8000]"},
      {batch + "--retry fine", "bdflat batch: --retry takes flat, not_flat, error"},
      {batch + "--variant v9", "bdflat batch: --variant must be v1..v5"},
      {"render x.obj -o x.png --size 10", "bdflat render: --size must be in [200, 8000]"},
  };
  for (const Case& c : cases) {
    const Run r = run_bdflat(c.args);
    INFO(c.args << " -> " << r.err);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK(has(r.err, c.expect));
    CHECK_FALSE(has(r.err, "::"));  // no C++ identifiers
    CHECK_FALSE(has(r.err, "scp."));
  }
}

TEST_CASE("cli.newcomer.closed_mesh_without_cones_explains_gauss_bonnet_and_reports") {
  const std::string out = scratch_file("sphere.obj"), rep = scratch_file("sphere.json");
  write(out, "# a good result of an earlier run\n");
  const Run r = run_bdflat("param " + kData + "/cube.obj -o " + out + " --report " + rep);
  CHECK(r.code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(has(r.err, "closed surface (a sphere, chi = 2)"));
  CHECK(has(r.err, "e.g. 8 cones of angle 3pi/2"));
  CHECK(has(r.err, "--cones FILE"));
  CHECK(slurp(out) == "# a good result of an earlier run\n");  // never overwritten
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["status"] == "error");
  CHECK(j["summary"]["status"] == "error");
  CHECK(has(j["message"].get<std::string>(), "8 cones of angle 3pi/2"));
  CHECK(j["input"]["mesh"] == kData + "/cube.obj");
}

TEST_CASE("cli.newcomer.cone_convention_is_visible_and_mistakes_are_caught") {
  const std::string tet = kData + "/tetrahedron.obj";
  const std::string one_based = scratch_file("tet1.cones");
  write(one_based,
        "1 3.141592653589793\n2 3.141592653589793\n3 3.141592653589793\n"
        "4 3.141592653589793\n");
  // Forgetting --cones-one-based: index 4 is out of range and the message says why.
  const std::string rep = scratch_file("tet1.json");
  const Run bad = run_bdflat("param " + tet + " --cones " + one_based + " -o " +
                             scratch_file("t.obj") + " --report " + rep);
  CHECK(bad.code == 1);
  CHECK(lines(bad.err) == 1);
  CHECK(has(bad.err, "vertex index 4 out of range"));
  CHECK(has(bad.err, "add --cones-one-based"));
  CHECK(nlohmann::json::parse(slurp(rep))["status"] == "error");
  // With it: stderr and the report name the convention and list the cones.
  const Run ok = run_bdflat("param " + tet + " --cones " + one_based + " --cones-one-based -o " +
                            scratch_file("t.obj") + " --report " + rep);
  CHECK(ok.code == 0);
  CHECK(has(ok.err, "1-based indices (--cones-one-based), values are angles (radians)"));
  CHECK(has(ok.err, "vertex 0 (line 1): angle 180 deg = 1 pi"));
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(has(j["input"]["cones_convention"].get<std::string>(), "1-based indices"));
  CHECK(j["targets"][3]["vertex"] == 3);
  // Curvatures given as angles (all negative): the hint names --cones-curvature.
  const std::string curv = scratch_file("neg.cones");
  write(curv, "0 -1.5\n1 -1.5\n");
  const Run c = run_bdflat("param " + tet + " --cones " + curv + " -o " + scratch_file("t.obj"));
  CHECK(c.code == 1);
  CHECK(has(c.err, "add --cones-curvature"));
  // A Th_hat file: stderr says so, with the first cones in degrees and multiples of pi.
  const Run th = run_bdflat("param " + kData + "/cube.obj --cones " + kData + "/cube_Th_hat -o " +
                            scratch_file("c.obj"));
  CHECK(th.code == 0);
  CHECK(has(th.err, "Th_hat (one value per vertex, file order), values are angles (radians)"));
  CHECK(has(th.err, "vertex 0 (line 1): angle 270 deg = 1.5 pi"));
  CHECK(has(th.err, "(3 more; the report's \"targets\" lists all)"));
}

TEST_CASE("cli.newcomer.kitten_one_based_curvature_file_shows_its_reading") {
  const std::string dir = kShared + "/movingcones";
  if (!fs::exists(dir + "/kitten-cones.txt")) {
    MESSAGE("shared data absent: " << dir << " skipped");
    return;
  }
  // The file's first line is "484 2.03997" (1-based curvatures): read 0-based, the listing
  // shows vertex 484 at line 1; read 1-based, vertex 483.
  const std::string base = "info " + dir + "/kitten.obj --cones " + dir +
                           "/kitten-cones.txt --cones-curvature --cones-renormalize";
  const Run zero = run_bdflat(base);
  CHECK(zero.code == 0);
  CHECK(has(zero.out, "0-based indices, values are curvatures"));
  CHECK(has(zero.out, "vertex 484 "));
  const Run one = run_bdflat(base + " --cones-one-based");
  CHECK(one.code == 0);
  CHECK(has(one.out, "1-based indices (--cones-one-based)"));
  CHECK(has(one.out, "vertex 483 "));
}

TEST_CASE("cli.newcomer.cone_options_are_shared_by_param_and_info") {
  const std::string args = kData + "/cube.obj --cones " + kData +
                           "/cube_Th_hat --cones-format th_hat --cones-tolerance 1e-6";
  CHECK(run_bdflat("info " + args).code == 0);
  CHECK(run_bdflat("param " + args + " --quiet -o " + scratch_file("shared.obj")).code == 0);
}

TEST_CASE("cli.newcomer.progress_has_a_legend_degrees_and_true_words") {
  const Run r = run_bdflat("param " + kData + "/cube.obj --cones " + kData + "/cube_Th_hat -o " +
                           scratch_file("p.obj"));
  REQUIRE(r.code == 0);
  CHECK(has(r.err, "progress, one line per iteration"));
  CHECK(has(r.err, "error = max |K - K0| over the vertices in degrees"));
  CHECK(has(r.err, " deg  energy "));
  // The finisher's row: CETM's "flat, accepted" or least-change flattening's "accepted".
  CHECK((has(r.err, "flat, accepted") || (has(r.err, "\nflatten ") && has(r.err, ": accepted"))));
  CHECK_FALSE(has(r.err, "line search failed"));
  CHECK_FALSE(has(r.err, "lambda"));
  CHECK(has(r.err, "bdflat param: flat after "));
  // --quiet keeps the one summary line.
  const Run q = run_bdflat("param " + kData + "/cube.obj --cones " + kData + "/cube_Th_hat -o " +
                           scratch_file("q.obj") + " --quiet");
  CHECK(q.code == 0);
  CHECK(lines(q.err) == 1);
  CHECK(q.err.rfind("bdflat param: flat after ", 0) == 0);
}

TEST_CASE("cli.newcomer.old_option_names_still_work") {
  CHECK(run_bdflat("param " + kData + "/cube.obj --cones " + kData + "/cube_Th_hat --quiet -o " +
                   scratch_file("old.obj") +
                   " --endgame-threshold 0.5 --cetm-threshold 1 --endgame-lambda 1e3 "
                   "--endgame-stall-steps 3 --endgame-stall-fraction 0.01")
            .code == 0);
}

TEST_CASE("cli.newcomer.uv_normalize_fits_the_unit_square") {
  const std::string mesh = kData + "/torus.obj";
  const std::string a = scratch_file("units.obj"), b = scratch_file("unit.obj"),
                    rep = scratch_file("unit.json");
  REQUIRE(run_bdflat("param " + mesh + " --quiet -o " + a).code == 0);
  REQUIRE(
      run_bdflat("param " + mesh + " --quiet --uv-normalize -o " + b + " --report " + rep).code ==
      0);
  auto range = [](const std::string& obj) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    std::istringstream in(slurp(obj));
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("vt ", 0) != 0) continue;
      std::istringstream f(line.substr(3));
      double uv[2];
      f >> uv[0] >> uv[1];
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], uv[k]), hi[k] = std::max(hi[k], uv[k]);
    }
    return std::array<double, 4>{lo[0], lo[1], hi[0], hi[1]};
  };
  const auto ra = range(a), rb = range(b);
  CHECK(std::max(ra[2] - ra[0], ra[3] - ra[1]) > 1.5);  // mesh units: not the unit square
  CHECK(rb[0] == doctest::Approx(0.0));
  CHECK(rb[1] == doctest::Approx(0.0));
  CHECK(std::max(rb[2], rb[3]) == doctest::Approx(1.0));
  // Aspect kept: width / height of the box unchanged.
  CHECK((rb[2] - rb[0]) / (rb[3] - rb[1]) == doctest::Approx((ra[2] - ra[0]) / (ra[3] - ra[1])));
  auto j = nlohmann::json::parse(slurp(rep));
  CHECK(j["uv"]["units"] == "unit_square");
  if (fs::exists(kVerify)) {
    CHECK(
        std::system(("python3 " + kVerify + " " + mesh + " " + b + " --angle-tol 1e-8 > /dev/null")
                        .c_str()) == 0);
  }
}

TEST_CASE("cli.newcomer.unmeetable_bounds_say_so") {
  // tests/data/cube.obj (26 vertices, its sides not planar) with its 8 corner cones under
  // sigma in [0.99, 1.01]: flattening it needs more distortion than that; the run ends saying
  // the bounds are likely too tight (libigl-tutorial-data/camel_b ends the same way).
  const Run r = run_bdflat("param " + kData + "/cube.obj --cones " + kData +
                           "/cube_Th_hat --max-sigma 1.01 --min-sigma 0.99 --quiet -o " +
                           scratch_file("tight.obj"));
  CHECK(r.code == 1);
  CHECK(has(r.err, "halvings did not lower the curvature error"));
  CHECK(has(r.err, "the distortion bounds are likely too tight for these cones"));
  // Without --quiet the V1 run that names the tightest bound shows its rows under a header.
  const Run v =
      run_bdflat("param " + kData + "/cube.obj --cones " + kData +
                 "/cube_Th_hat --max-sigma 1.01 --min-sigma 0.99 -o " + scratch_file("tight2.obj"));
  CHECK(v.code == 1);
  const size_t header = v.err.find("tightest bound: the bounds stopped the run");
  REQUIRE(header != std::string::npos);
  // Its rows, up to its finisher (CETM or least-change flattening).
  CHECK((v.err.find("\ncetm ", header) != std::string::npos ||
         v.err.find("\nflatten ", header) != std::string::npos));
}
