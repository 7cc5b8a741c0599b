// `bdflat socp` end to end: runs the real executable (BDFLAT_EXE) on the CBF files in
// tests/data/cbf and checks the JSON, exit codes and error messages.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct Run {
  int exit_code = -1;
  std::string out;  // stdout and stderr
};

Run run_socp(const std::string& args) {
  const std::string cmd = std::string(BDFLAT_EXE) + " socp " + args + " 2>&1";
  Run r;
  std::FILE* pipe = popen(cmd.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buf[4096];
  size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string data(const std::string& name) {
  return std::string(BDFLAT_TEST_DATA_DIR) + "/cbf/" + name;
}

}  // namespace

TEST_CASE("cli.socp.feasible_json_objective") {
  const Run r = run_socp(data("feasible_qr_max.cbf") + " --json");
  CAPTURE(r.out);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "solved");
  CHECK(j["objsense"] == "MAX");
  // Known optimum: x0 = 0.5, x1 = sqrt(1.75), value 3.5 + sqrt(1.75).
  CHECK(j["objective"].get<double>() == doctest::Approx(3.5 + std::sqrt(1.75)).epsilon(1e-7));
  CHECK(j["pcost"].get<double>() == doctest::Approx(-(3.5 + std::sqrt(1.75))).epsilon(1e-7));
  CHECK(j["iterations"].get<int>() > 0);
  CHECK(j["log"].size() >= j["iterations"].get<size_t>());  // may include iteration 0
  CHECK(j["residuals"]["pres"].get<double>() < 1e-6);
  CHECK(j["size"]["rotated_cones_mapped"] == 1);
}

TEST_CASE("cli.socp.minimal_text_output") {
  const Run r = run_socp(data("minimal.cbf") + " --tol 1e-9 --max-iter 50");
  CAPTURE(r.out);
  CHECK(r.exit_code == 0);
  CHECK(r.out.find("status      solved") != std::string::npos);
  CHECK(r.out.find("objective") != std::string::npos);
}

TEST_CASE("cli.socp.equilibrate_option") {
  // Off by default; --equilibrate N turns the Ruiz passes on (echoed in the JSON settings)
  // and gives the same optimum; a negative count is a usage error.
  const Run off = run_socp(data("minimal.cbf") + " --json");
  const Run on = run_socp(data("minimal.cbf") + " --json --equilibrate 10");
  REQUIRE(off.exit_code == 0);
  REQUIRE(on.exit_code == 0);
  const auto a = nlohmann::json::parse(off.out), b = nlohmann::json::parse(on.out);
  CHECK(a["settings"]["equilibrate_passes"] == 0);
  CHECK(b["settings"]["equilibrate_passes"] == 10);
  CHECK(b["status"] == "solved");
  CHECK(b["objective"].get<double>() ==
        doctest::Approx(a["objective"].get<double>()).epsilon(1e-7));
  const Run bad = run_socp(data("minimal.cbf") + " --equilibrate -1");
  CHECK(bad.exit_code == 2);
  CHECK(bad.out.find("--equilibrate") != std::string::npos);
}

TEST_CASE("cli.socp.infeasible_exit_code") {
  const Run r = run_socp(data("infeasible.cbf") + " --json");
  CAPTURE(r.out);
  CHECK(r.exit_code == 1);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "primal_infeasible");
}

TEST_CASE("cli.socp.malformed_names_the_line") {
  const Run r = run_socp(data("malformed_cone.cbf"));
  CHECK(r.exit_code == 2);
  CHECK_MESSAGE(r.out.find("malformed_cone.cbf:10: VAR: bad cone name 'QQ'") != std::string::npos,
                r.out);
}

TEST_CASE("cli.socp.usage_errors") {
  CHECK(run_socp("").exit_code == 2);
  CHECK(run_socp(data("minimal.cbf") + " --tol abc").exit_code == 2);
  CHECK(run_socp(data("minimal.cbf") + " --bogus").exit_code == 2);
  const Run missing = run_socp("/nonexistent/file.cbf");
  CHECK(missing.exit_code == 2);
  CHECK(missing.out.find("/nonexistent/file.cbf") != std::string::npos);
  const Run help = run_socp("--help");
  CHECK(help.exit_code == 0);
  CHECK(help.out.find("usage: bdflat socp") != std::string::npos);
}
