// Out of memory during `bdflat param` (issue 19): under an address-space limit (prlimit
// --as) that the start fits in but the solve does not, the run ends with the error status in
// its report and a message saying "out of memory", exit code 1 (not an abort, not a hang in
// OpenBLAS: kernels/blas_buffers.h), and no output file, an existing one left untouched.
// The limit is placed 24 MiB above the peak virtual size of a tiny run with the same
// settings under a roomy limit, measured here, so it adapts to the machine's thread stacks and
// BLAS buffers.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace bdflat::cli_test {
namespace {

namespace fs = std::filesystem;

nlohmann::json read_json(const fs::path& p) { return nlohmann::json::parse(slurp(p.string())); }

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BDFLAT_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define BDFLAT_TEST_ASAN 1
#endif

TEST_CASE("cli.param.out_of_memory_is_an_error_with_its_report") {
#ifdef BDFLAT_TEST_ASAN
  // ASan reserves terabytes of shadow address space: no address-space limit can hold it.
  MESSAGE("skipped under AddressSanitizer (the Release suite runs it)");
  return;
#endif
  const fs::path tiny = scratch("oom_tiny.obj"), big = scratch("oom_big.obj");
  write_torus(tiny, 8, 4);
  write_torus(big, 160, 80);  // 25,600 faces: ~200 MiB resident, ~170 MiB over the start
  // Two threads asked for: under a limit the run takes one (kernels::blas_safe_threads), so
  // that no concurrent BLAS call can need a new buffer at the limit (with two, this test hung
  // once in CI before that rule).
  const std::string common = " --threads 2 --max-iterations 1 --quiet";
  const auto limited = [](double mib) {
    return "timeout -s KILL 120 prlimit --as=" +
           std::to_string(static_cast<long long>(mib * 1048576.0)) + " ";
  };
  // The tiny run's address space under a roomy limit (4 GiB): the same start as the big run's.
  const fs::path tiny_report = scratch("oom_tiny.json");
  REQUIRE(run(limited(4096.0) + kExe + " param " + tiny.string() + " -o " +
              scratch("oom_tiny_uv.obj").string() + " --report " + tiny_report.string() + common) !=
          -1);
  const nlohmann::json t = read_json(tiny_report);
  REQUIRE(t["memory"]["peak_virtual_mib"].is_number());
  CHECK(t["threads_used"] == 1);
  CHECK(t["settings"]["threads"] == 2);
  // 24 MiB over the start: the big run (~50 MiB more address space on one thread) cannot fit.
  const double limit_mib = t["memory"]["peak_virtual_mib"].get<double>() + 24.0;

  const fs::path out = scratch("oom_out.obj"), report = scratch("oom_report.json");
  { std::ofstream(out) << "# a good earlier output\n"; }
  const std::string cmd = limited(limit_mib) + kExe + " param " + big.string() + " -o " +
                          out.string() + " --report " + report.string() + common + " 2> " +
                          scratch("oom.stderr").string();
  const int rc = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(rc));
  CHECK(WEXITSTATUS(rc) == 1);  // 137: killed by the timeout (a hang), 134: abort
  const std::string err = slurp(scratch("oom.stderr").string());
  CHECK(err.find("out of memory") != std::string::npos);
  CHECK(err.find("address-space limit") != std::string::npos);
  const nlohmann::json j = read_json(report);
  CHECK(j["summary"]["status"] == "error");
  CHECK(j["summary"]["message"].get<std::string>().rfind("out of memory", 0) == 0);
  // It ran out in the solve, after the start: more resident memory than the whole tiny run.
  CHECK(j["memory"]["peak_rss_mib"].get<double>() > t["memory"]["peak_rss_mib"].get<double>());
  CHECK(j["memory"]["address_space_limit_mib"].get<double>() == doctest::Approx(limit_mib));
  CHECK(slurp(out.string()) == "# a good earlier output\n");
  CHECK_FALSE(fs::exists(scratch("oom_out.not_flat.obj")));
}

// Without an address-space limit a run takes the threads asked for.
TEST_CASE("cli.param.threads_used_without_a_memory_limit") {
  const fs::path tiny = scratch("nolimit_tiny.obj"), report = scratch("nolimit.json");
  write_torus(tiny, 8, 4);
  REQUIRE(run(kExe + " param " + tiny.string() + " -o " + scratch("nolimit_uv.obj").string() +
              " --report " + report.string() + " --threads 2 --quiet") == 0);
  const nlohmann::json j = read_json(report);
  CHECK(j["summary"]["status"] == "flat");
  CHECK(j["threads_used"] == 2);
  CHECK(j["memory"]["address_space_limit_mib"].is_null());
}

}  // namespace
}  // namespace bdflat::cli_test
