// `bdflat batch` end to end on tests/data: the table and summary, thumbnails, resume
// (same settings skip, --retry, changed settings rerun), a model that overruns its time
// limit (a FIFO as mesh: the child blocks on it) killed into an error row, and a batch
// stopped by SIGTERM midway that leaves a valid table and resumes.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"

namespace fs = std::filesystem;

namespace {

using namespace bdflat::cli_test;  // kExe, kData, scratch_dir, slurp, run

// A folder with cube (+ cube_Th_hat), torus, grid_disk and tetrahedron (no cones: error).
fs::path models(const std::string& name) {
  const fs::path d = scratch_dir() / name / "data";
  fs::create_directories(d);
  for (const char* f :
       {"cube.obj", "cube_Th_hat", "torus.obj", "grid_disk.obj", "tetrahedron.obj"}) {
    fs::copy_file(kData + "/" + f, d / f, fs::copy_options::overwrite_existing);
  }
  return d;
}

std::vector<nlohmann::json> jsonl(const fs::path& p) {
  std::vector<nlohmann::json> rows;
  std::istringstream in(slurp(p));
  for (std::string l; std::getline(in, l);) {
    if (!l.empty()) rows.push_back(nlohmann::json::parse(l));
  }
  return rows;
}

nlohmann::json row_of(const std::vector<nlohmann::json>& rows, const std::string& name) {
  for (const auto& r : rows) {
    if (r["name"] == name) return r;
  }
  return nullptr;
}

}  // namespace

TEST_CASE("cli.batch.table_summary_thumbnails_and_resume") {
  const fs::path data = models("run");
  const fs::path out = scratch_dir() / "run" / "out";
  const std::string base = kExe + " batch " + data.string() + " --out " + out.string();
  std::string log;
  REQUIRE(run(base + " --jobs 2", &log) == 0);
  CHECK(log.find("4 ran (3 flat, 0 not flat, 1 error), 0 skipped") != std::string::npos);
  const auto rows = jsonl(out / "results.jsonl");
  REQUIRE(rows.size() == 4);
  const auto cube = row_of(rows, "data/cube");
  REQUIRE(cube.is_object());
  CHECK(cube["status"] == "flat");
  CHECK(cube["num_cones"].get<int>() > 0);
  CHECK(cube["faces"].get<int>() > 0);
  CHECK(cube["peak_memory_mb"].get<double>() > 0);
  CHECK(cube["threads"] == 1);  // 2 CPUs / 2 jobs, or 1 CPU
  CHECK(fs::exists(cube["output"].get<std::string>()));
  CHECK(fs::exists(cube["thumbnail"].get<std::string>()));
  CHECK(row_of(rows, "data/torus")["status"] == "flat");
  CHECK(row_of(rows, "data/grid_disk")["status"] == "flat");
  CHECK(row_of(rows, "data/grid_disk")["boundary_loops"] == 1);
  const auto tet = row_of(rows, "data/tetrahedron");
  CHECK(tet["status"] == "error");
  CHECK(tet["message"].get<std::string>().find("Gauss-Bonnet") != std::string::npos);
  CHECK(tet["faces"] == 4);  // from bdflat info: param wrote no report
  CHECK(tet["genus"] == 0);
  const std::string csv = slurp(out / "results.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);
  const std::string md = slurp(out / "summary.md");
  CHECK(md.find("4 models (variant v1: 4): **3 flat**, 0 not flat, 1 error.") != std::string::npos);
  CHECK(md.find("thumbs/data/cube.png") != std::string::npos);
  CHECK(md.find("Figure 9") != std::string::npos);

  // Same settings: nothing runs. --retry error: the tetrahedron again. Other settings: all.
  REQUIRE(run(base + " --jobs 2", &log) == 0);
  CHECK(log.find("0 ran (0 flat, 0 not flat, 0 error), 4 skipped") != std::string::npos);
  REQUIRE(run(base + " --retry error", &log) == 0);
  CHECK(log.find("1 ran (0 flat, 0 not flat, 1 error), 3 skipped") != std::string::npos);
  REQUIRE(run(base + " --max-iterations 60 --jobs 2", &log) == 0);
  CHECK(log.find("4 ran (3 flat, 0 not flat, 1 error), 0 skipped") != std::string::npos);
  const auto again = jsonl(out / "results.jsonl");
  CHECK(again.size() == 4);  // compacted at the end of the run
  CHECK(row_of(again, "data/cube")["args"].get<std::string>().find("--max-iterations 60") !=
        std::string::npos);
}

TEST_CASE("cli.batch.usage_errors") {
  std::string log;
  CHECK(run(kExe + " batch", &log) == 2);
  CHECK(run(kExe + " batch " + kData + "/cube.obj", &log) == 2);
  CHECK(log.find("--out DIR is required") != std::string::npos);
  CHECK(run(kExe + " batch " + kData + "/cube.obj --out x --shard 3/2", &log) == 2);
  CHECK(run(kExe + " batch " + kData + "/cube.obj --out x --retry sometimes", &log) == 2);
  CHECK(run(kExe + " batch " + kData + "/cube.obj --out x --output y", &log) == 2);
  CHECK(run(kExe + " batch /no/such/mesh.obj --out " + (scratch_dir() / "e").string(), &log) == 1);
  CHECK(log.find("/no/such/mesh.obj") != std::string::npos);
  CHECK(run(kExe + " batch --merge /no/such/dir", &log) == 1);
}

TEST_CASE("cli.batch.time_limit_kills_an_overrunning_model") {
  fs::create_directories(scratch_dir() / "kill");
  const fs::path fifo = scratch_dir() / "kill" / "hang.obj";
  REQUIRE(mkfifo(fifo.c_str(), 0644) == 0);  // param blocks opening it: it never finishes
  const fs::path out = scratch_dir() / "kill" / "out";
  std::string log;
  REQUIRE(run(kExe + " batch " + fifo.string() + " --out " + out.string() +
                  " --time-limit 0.5 --kill-grace 0.5",
              &log) == 0);
  const auto rows = jsonl(out / "results.jsonl");
  REQUIRE(rows.size() == 1);
  CHECK(rows[0]["status"] == "error");
  CHECK(rows[0]["stop_reason"] == "killed");
  CHECK(rows[0]["signal"].get<std::string>().rfind("SIGTERM", 0) == 0);
  CHECK(rows[0]["wall_s"].get<double>() >= 1.0);
}

TEST_CASE("cli.batch.sigterm_midway_leaves_a_valid_table_and_resumes") {
  const fs::path data = models("stop");
  const fs::path fifo = scratch_dir() / "stop" / "hang.obj";
  REQUIRE(mkfifo(fifo.c_str(), 0644) == 0);
  const fs::path out = scratch_dir() / "stop" / "out";
  // The FIFO (size 0) runs first and blocks one of the two slots; the other finishes the
  // four real models; then the batch gets SIGTERM.
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    const std::string o = out.string(), d = data.string(), f = fifo.string();
    freopen("/dev/null", "w", stderr);
    execl(kExe.c_str(), kExe.c_str(), "batch", f.c_str(), d.c_str(), "--out", o.c_str(), "--jobs",
          "2", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  bool four = false;
  for (int i = 0; i < 600 && !four; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    four = fs::exists(out / "results.jsonl") && jsonl(out / "results.jsonl").size() == 4;
  }
  REQUIRE(four);
  kill(pid, SIGTERM);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  // The stopped model has no row; the table and summary hold the four finished ones.
  CHECK(jsonl(out / "results.jsonl").size() == 4);
  const std::string csv = slurp(out / "results.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);
  CHECK(csv.find("hang.obj") == std::string::npos);  // ("least_change" holds "hang")
  CHECK(slurp(out / "summary.md").find("4 models") != std::string::npos);
  // Resume: the four are skipped.
  std::string log;
  REQUIRE(run(kExe + " batch " + data.string() + " --out " + out.string(), &log) == 0);
  CHECK(log.find("0 ran (0 flat, 0 not flat, 0 error), 4 skipped") != std::string::npos);
}
