// Rows of a batch on disk and their tables: append + read back (last row per model wins,
// a torn line is skipped), CSV quoting, the summary's counts and statistics, and rows built
// from a param report or from a crashed child.
#include "batch_table.h"

#include <doctest/doctest.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "batch_row.h"
#include "batch_summary.h"

namespace bdflat::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path scratch(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("bdflat_batch_table_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

json row(const std::string& name, const std::string& status, const std::string& at, double it) {
  return {{"name", name},
          {"status", status},
          {"finished_at", at},
          {"scp_iterations", it},
          {"wall_s", it / 10.0},
          {"variant", "v1"},
          {"message", "m, with \"quotes\""}};
}

TEST_CASE("batch.table.append_read_latest_and_torn_lines") {
  const fs::path d = scratch("rows");
  const std::string all = rows_file(d.string(), 0, 0);
  CHECK(all == (d / "results.jsonl").string());
  CHECK(rows_file(d.string(), 2, 5) == (d / "shards/2-of-5.jsonl").string());
  REQUIRE(append_row(all, row("a", "not_flat", "2026-01-01T00:00:00.000Z", 500)));
  REQUIRE(append_row(all, row("b", "flat", "2026-01-01T00:00:01.000Z", 12)));
  // A torn last line (batch killed inside a write), then a later row for a.
  std::ofstream(all, std::ios::app) << "{\"name\": \"c\", \"sta";
  REQUIRE(append_row(all, row("a", "flat", "2026-01-01T00:00:02.000Z", 30)));
  // A shard's row for b that finished earlier than the one above: the later one stays.
  REQUIRE(
      append_row(rows_file(d.string(), 1, 2), row("b", "error", "2025-12-31T00:00:00.000Z", 1)));
  const RowSet rows = read_rows(d.string());
  CHECK(rows.current.size() == 2);
  CHECK(rows.current.at("a")["status"] == "flat");
  CHECK(rows.current.at("b")["status"] == "flat");
  CHECK(rows.warnings.size() == 1);  // the torn line, alone on its line

  REQUIRE(write_tables(d.string(), rows, /*compact_jsonl=*/true));
  const std::string csv = slurp(d / "results.csv");
  CHECK(csv.rfind("name,mesh,cones,variant,status,", 0) == 0);
  CHECK(csv.find("\"m, with \"\"quotes\"\"\"") != std::string::npos);
  std::istringstream lines(slurp(d / "results.jsonl"));
  int n = 0;
  for (std::string l; std::getline(lines, l);) ++n;
  CHECK(n == 2);  // compacted: one row per model
  const std::string md = slurp(d / "summary.md");
  CHECK(md.find("2 models (variant v1: 2): **2 flat**, 0 not flat, 0 error.") != std::string::npos);
  CHECK(md.find("median 21.0, mean 21.0, min 12.0, max 30.0 (2 models)") != std::string::npos);
}

TEST_CASE("batch.table.csv_fields_and_quantiles") {
  CHECK(csv_field(nullptr) == "");
  CHECK(csv_field(3) == "3");
  CHECK(csv_field(0.1234567891) == "0.123457");
  CHECK(csv_field("plain") == "plain");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field(true) == "true");
  CHECK(quantile({3, 1, 2}, 0.5) == 2);
  CHECK(quantile({1, 2, 3, 4}, 0.5) == doctest::Approx(2.5));
  CHECK(quantile({5}, 0.9) == 5);
}

TEST_CASE("batch.row.from_report_and_from_crashes") {
  ModelSpec m;
  m.name = "d/cube";
  m.mesh = "/d/cube.obj";
  m.cones = "/d/cube_Th_hat";
  BatchOptions o;
  const JobPaths p = job_paths("/out", m);
  const json report = {
      {"status", "flat"},
      {"message", "flat after 3"},
      {"settings", {{"variant", "v1"}}},
      {"scp",
       {{"iterations", 3},
        {"ipm_iterations", 41},
        {"stop_reason", "flat"},
        {"finisher", "cetm"},
        {"final_curvature_error", 1e-13},
        {"solver_events",
         {{"factor_retries", 4},
          {"best_iterate_returns", 1},
          {"exact_resolves", 0},
          {"kkt_path_switches", 0},
          {"unusable_subproblems", 2}}}}},
      {"distortion",
       {{"sqrt_tau", {{"max", 1.5}, {"mean", 1.1}}}, {"k", {{"max", 0.2}, {"mean", 0.05}}}}},
      {"flips", 0},
      {"worst_angle_error", 2e-14},
      {"cones", 8},
      {"input",
       {{"vertices", 8}, {"faces", 12}, {"genus", 0}, {"boundary_loops", 0}, {"components", 1}}},
      {"timings", {{"total_s", 0.5}, {"scp_s", 0.4}}},
      {"threads_used", 2},
      {"output", "/out/models/d/cube.obj"}};
  RunFacts f;
  f.exit.exited = true;
  f.exit.exit_code = 0;
  f.exit.peak_rss_mb = 30;
  f.wall_s = 0.7;
  const json r = make_row(m, o, p, f, report, std::nullopt);
  for (const std::string& c : row_columns()) CHECK(r.contains(c));
  CHECK(r["status"] == "flat");
  CHECK(r["faces"] == 12);
  CHECK(r["num_cones"] == 8);
  CHECK(r["ipm_iterations"] == 41);
  CHECK(r["max_sqrt_tau"] == 1.5);
  CHECK(r["mean_k"] == 0.05);
  CHECK(r["peak_memory_mb"] == 30.0);
  CHECK(r["cetm_s"].is_null());
  CHECK(r["factor_retries"] == 4);
  CHECK(r["best_iterate_returns"] == 1);
  CHECK(r["unusable_subproblems"] == 2);
  CHECK(r["tightest_max_sqrt_tau"].is_null());  // the bounds did not stop this run
  CHECK(r["threads_used"] == 2);
  CHECK(r["settings_hash"] == settings_hash(m, o));

  RunFacts crash = f;
  crash.exit.exited = false;
  crash.exit.term_signal = SIGSEGV;
  crash.log_first_line = "";
  const json info = {{"vertices", 8}, {"faces", 12}, {"genus", 0}, {"boundary_loops", 0}};
  const json c = make_row(m, o, p, crash, std::nullopt, info);
  CHECK(c["status"] == "error");
  CHECK(c["message"].get<std::string>().find("killed by SIGSEGV") == 0);
  CHECK(c["signal"].get<std::string>().find("SIGSEGV") == 0);
  CHECK(c["faces"] == 12);
  CHECK(c["exit_code"].is_null());

  RunFacts failed = f;
  failed.exit.exit_code = 1;
  failed.log_first_line = "bdflat param: x.obj:3: bad vertex";
  const json e = make_row(m, o, p, failed, std::nullopt, std::nullopt);
  CHECK(e["status"] == "error");
  CHECK(e["message"] == "bdflat param: x.obj:3: bad vertex");

  RunFacts slow = f;
  slow.exit.exited = false;
  slow.exit.term_signal = SIGTERM;
  slow.killed_for_time = true;
  const json k = make_row(m, o, p, slow, std::nullopt, std::nullopt);
  CHECK(k["status"] == "error");
  CHECK(k["stop_reason"] == "killed");
  CHECK(k["message"].get<std::string>().find("time limit") != std::string::npos);
}

}  // namespace
}  // namespace bdflat::cli
