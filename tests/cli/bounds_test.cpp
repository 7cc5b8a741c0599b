// Distortion bounds that the start breaks or that cannot be met together (issue 19):
// * a start metric outside the bounds starts from its uniform scale inside them [CLW16 §7.1,
//   §7.2] (the input cube grid, already flat, with --max-sigma 0.9: flat with sigma_a <= 0.9);
// * bounds too tight for the cones end not_flat with the bounded metric (inside the bounds),
//   and the report names the tightest bound that can be met (the V1 result); asking for that
//   bound then gives a flat, verified map.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace bdflat::cli_test {
namespace {

namespace fs = std::filesystem;

nlohmann::json report_of(const fs::path& p) { return nlohmann::json::parse(slurp(p.string())); }

bool verify(const std::string& mesh, const std::string& out, const std::string& extra = "") {
  if (!fs::exists(kVerify) || run("python3 --version") != 0) {
    MESSAGE("verify_uv.py not found at " << kVerify << ": independent check skipped");
    return true;
  }
  return run("python3 " + kVerify + " " + mesh + " " + out + " --angle-tol 1e-8 " + extra) == 0;
}

TEST_CASE("cli.param.start_outside_the_bounds_is_scaled_into_them") {
  const std::string mesh = kData + "/cube_grid.obj";
  const fs::path out = scratch("bounds_scaled.obj"), rep = scratch("bounds_scaled.json");
  REQUIRE(run(kExe + " param " + mesh + " --cones " + kData + "/cube_grid_Th_hat -o " +
              out.string() + " --max-sigma 0.9 --report " + rep.string()) == 0);
  const nlohmann::json j = report_of(rep);
  CHECK(j["summary"]["status"] == "flat");
  CHECK(j["scp"]["start_scale"].get<double>() < 0.81);  // sigma^2 scales with it
  CHECK(j["distortion"]["sigma_a"]["max"].get<double>() <= 0.9 * (1 + 1e-6));
  CHECK(verify(mesh, out.string(), "--cones " + th_hat_to_cones(kData + "/cube_grid_Th_hat")));
}

// A positive subnormal option value is a finite number ('--min-sigma 1e-320' was "not a
// finite number"): kept by every floating option. The bound options are squared: a square
// past the doubles is refused where no face can meet it and kept where every face does.
TEST_CASE("cli.param.subnormal_and_out_of_range_numbers") {
  const std::string base =
      kExe + " param " + kData + "/grid_disk.obj --quiet -o " + scratch("subnormal.obj").string();
  for (const std::string opt :
       {"--min-sigma 1e-320", "--max-sigma 1e200", "--max-k 1e200", "--proximal-weight 1e-320",
        "--time-limit 1e300", "--stall-fraction 1e-320"}) {
    std::string out;
    INFO(opt);
    CHECK(run(base + " " + opt, &out) == 0);
    CHECK(out.find("not a finite number") == std::string::npos);
  }
  struct Refused {
    std::string opt, says;
  };
  for (const Refused& r : std::initializer_list<Refused>{
           {"--max-sigma 1e-320",
            "--max-sigma 1e-320: no face can meet it (its square underflows to 0"},
           {"--min-sigma 1e200", "--min-sigma 1e200: no face can meet it (its square overflows"},
           {"--min-sigma 1e-400", "'1e-400' is out of range (not 0, but nearer to 0 than"},
           {"--max-sigma 1e400", "'1e400' is out of range (beyond the largest double"},
           {"--max-sigma inf", "'inf' is not a finite number"}}) {
    std::string out;
    INFO(r.opt);
    CHECK(run(base + " " + r.opt, &out) == 2);
    CHECK(out.find(r.says) != std::string::npos);
  }
}

TEST_CASE("cli.param.bounds_that_cannot_be_met_name_the_tightest_one") {
  const std::string mesh = kData + "/torus.obj";  // genus 1, no cones: flat needs distortion
  const fs::path out = scratch("bounds_tight.obj"), rep = scratch("bounds_tight.json");
  CHECK(run(kExe + " param " + mesh + " -o " + out.string() +
            " --max-sigma 1.05 --min-sigma 0.95 --report " + rep.string()) == 1);
  const nlohmann::json j = report_of(rep);
  CHECK(j["summary"]["status"] == "not_flat");
  CHECK(j["summary"]["stop_reason"] == "no_progress");
  CHECK_FALSE(fs::exists(out));
  CHECK(fs::exists(scratch("bounds_tight.not_flat.obj")));
  // The partial metric is inside the bounds asked for.
  CHECK(j["distortion"]["sigma_a"]["max"].get<double>() <= 1.05 * (1 + 1e-6));
  CHECK(j["distortion"]["inv_sigma_b"]["max"].get<double>() <= (1 / 0.95) * (1 + 1e-6));
  // It stopped with no step lowering the error: the last loose subproblem was re-solved
  // exactly first (scp loop.cpp), which the fallback counters must show.
  const int exact = j["scp"]["solver_events"]["exact_resolves"].get<int>();
  CHECK(exact >= 1);
  CHECK(exact <= j["scp"]["iterations"].get<int>());
  const nlohmann::json& t = j["tightest_bound"];
  REQUIRE(t["computed"] == true);
  REQUIRE(t["v1_status"] == "flat");
  const double T = t["max_sqrt_tau"].get<double>();
  CHECK(T > 1.05);
  CHECK(t["min_sigma"].get<double>() == doctest::Approx(1 / T));
  CHECK(j["summary"]["message"].get<std::string>().find("tightest symmetric bound") !=
        std::string::npos);

  // The bound named can be met: a flat, verified map within it (0.1% slack for the rounding).
  char bounds[96];
  std::snprintf(bounds, sizeof bounds, " --max-sigma %.9g --min-sigma %.9g", T * 1.001,
                1 / (T * 1.001));
  const fs::path out2 = scratch("bounds_met.obj"), rep2 = scratch("bounds_met.json");
  REQUIRE(run(kExe + " param " + mesh + " -o " + out2.string() + bounds + " --report " +
              rep2.string()) == 0);
  const nlohmann::json j2 = report_of(rep2);
  CHECK(j2["summary"]["max_sqrt_tau"].get<double>() <= T * 1.001 * (1 + 1e-6));
  CHECK_FALSE(j2.contains("tightest_bound"));
  char tau[32];
  std::snprintf(tau, sizeof tau, "%.9g", T * 1.001 * (1 + 1e-6));
  CHECK(verify(mesh, out2.string(), std::string("--max-sqrt-tau ") + tau));
}

TEST_CASE("cli.param.report_counts_solver_fallbacks_and_memory") {
  const fs::path out = scratch("events.obj"), rep = scratch("events.json");
  REQUIRE(run(kExe + " param " + kData + "/torus2.obj --cones " + kData + "/torus2_Th_hat -o " +
              out.string() + " --report " + rep.string()) == 0);
  const nlohmann::json j = report_of(rep);
  const nlohmann::json& e = j["scp"]["solver_events"];
  for (const char* k : {"factor_retries", "best_iterate_returns", "exact_resolves",
                        "kkt_path_switches", "unusable_subproblems"}) {
    REQUIRE(e.contains(k));
  }
  // torus2 needs no fallback: every subproblem used, none re-solved on the other KKT path.
  CHECK(e["unusable_subproblems"] == 0);
  CHECK(e["kkt_path_switches"] == 0);
  CHECK(e["best_iterate_returns"] == 0);
  CHECK(j["memory"]["peak_rss_mib"].get<double>() > 1.0);
  CHECK(j["memory"]["peak_virtual_mib"].get<double>() >= j["memory"]["peak_rss_mib"].get<double>());
}

}  // namespace
}  // namespace bdflat::cli_test
