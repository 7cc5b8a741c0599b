// `bdflat socp` end to end: runs the real executable (BDFLAT_EXE) on the CBF files in
// tests/data/cbf and checks the JSON, exit codes and error messages.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/cli_support.h"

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

// --tol loosens the feasibility and gap tests only: an early iterate of a feasible problem
// must not pass as a certificate of infeasibility (at --tol 0.5 this one was "dual infeasible").
TEST_CASE("cli.socp.loose_tol_keeps_the_certificate_tolerance") {
  for (const char* tol : {"0.5", "0.1", "0.01"}) {
    CAPTURE(tol);
    const Run r = run_socp(data("feasible_qr_max.cbf") + " --json --tol " + tol);
    CAPTURE(r.out);
    REQUIRE(r.exit_code == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["status"] == "solved");
    CHECK(j["residuals"]["pres"].get<double>() <= std::stod(tol));
  }
}

TEST_CASE("cli.socp.quadratic_epigraph_known_optimum") {
  // The QR cone over w is read back as the quadratic 1.5((x0 - 1)² + (x1 + 2)²): n = 2,
  // P = 3 I, and the optimum 41/6 of the file (tests/data/cbf/README.md).
  const Run r = run_socp(data("quadratic_epigraph.cbf") + " --json");
  CAPTURE(r.out);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "solved");
  CHECK(j["objective"].get<double>() == doctest::Approx(41.0 / 6).epsilon(1e-7));
  CHECK(j["size"]["n"] == 2);
  CHECK(j["size"]["nnz_P"] == 2);
  CHECK(j["size"]["soc"] == 0);
  CHECK(j["size"]["quadratic_epigraphs_read_as_P"] == 1);
  CHECK(j["size"]["rotated_cones_mapped"] == 0);
  const Run text = run_socp(data("quadratic_epigraph.cbf"));
  CHECK(text.out.find("1 epigraph cone(s) read as P (2 nonzeros)") != std::string::npos);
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

TEST_CASE("cli.socp.replays_a_dump_with_the_proximal_term") {
  // param --dump-socp writes the default subproblem's proximal term ½ρ·Σ c_e y_e² as the
  // epigraph QR cone over all edges; the replay reads it back as P (one epigraph, P != 0) and
  // solves it, with the variables of the dump without the term (--proximal-weight 0).
  namespace ct = bdflat::cli_test;
  const std::string mesh = ct::scratch_file("socp_torus.obj");
  ct::write_torus(mesh, 30, 15);  // not flat at the start: SCP iteration 1 is dumped
  auto dump = [&](const std::string& name, const std::string& extra) {
    const std::string prefix = ct::scratch_file(name);
    REQUIRE(ct::run(ct::kExe + " param " + mesh + " -o " + ct::scratch_file(name + ".obj") +
                    " --max-iterations 1 --quiet " + extra + " --dump-socp " + prefix) != -1);
    const Run r = run_socp(prefix + "1.cbf --json");
    REQUIRE_MESSAGE(r.exit_code == 0, r.out);
    return nlohmann::json::parse(r.out);
  };
  const nlohmann::json with = dump("prox", ""), without = dump("noprox", "--proximal-weight 0");
  CHECK(with["status"] == "solved");
  CHECK(with["size"]["quadratic_epigraphs_read_as_P"] == 1);
  CHECK(with["size"]["nnz_P"].get<int64_t>() > 0);
  CHECK(without["size"]["quadratic_epigraphs_read_as_P"] == 0);
  CHECK(without["size"]["nnz_P"] == 0);
  CHECK(with["size"]["n"] == without["size"]["n"]);
  CHECK(with["size"]["soc"] == without["size"]["soc"]);
}
