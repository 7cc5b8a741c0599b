// `bdflat batch INPUTS... --out DIR [options] [param options]`: run `bdflat param` over many
// models, each in its own child process, into a resumable results table (batch_runner.h,
// batch_table.h), and `bdflat batch --merge DIR` to rebuild the table of a sharded run.
// Exit codes: 0 the batch ran to the end (the models' outcomes are in the table), 1 the
// batch could not run (inputs, DIR), 2 usage error, 128 + signal when stopped by a signal.
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "batch_inputs.h"
#include "batch_param_options.h"
#include "batch_runner.h"
#include "batch_table.h"
#include "command.h"
#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat batch INPUTS... --out DIR [options] [param options]\n"
    "       bdflat batch --merge DIR\n"
    "  Runs bdflat param over every model, each in its own process, into DIR/results.csv,\n"
    "  DIR/results.jsonl and DIR/summary.md (outputs, reports and logs in DIR/models/,\n"
    "  thumbnails in DIR/thumbs/). A rerun skips the models whose row has the same settings.\n"
    "  INPUTS                mesh files (.obj/.off/.ply), folders (searched recursively) or list\n"
    "                        files: 'mesh [cones|- [param options]]' per line, # comments, paths\n"
    "                        relative to the list. Cones next to a mesh are found as\n"
    "                        <stem>_Th_hat or <stem>-cones.txt (MovingCones: 1-based curvatures,\n"
    "                        renormalized); none: every interior vertex flat\n"
    "  --out DIR             results directory (created)\n"
    "  --jobs N              models at once (default 1)\n"
    "  --threads N           threads per model (default max(1, CPUs / jobs))\n"
    "  --time-limit S        per model: param --time-limit S, and the process is killed\n"
    "                        (SIGTERM, then SIGKILL) at S + --kill-grace seconds\n"
    "  --kill-grace S        (default 60)    --variant v1..v5 (default v1)\n"
    "  --retry LIST          rerun models whose status is in LIST (e.g. not_flat,error) even\n"
    "                        with the same settings\n"
    "  --shard I/N           run the I-th of N deterministic parts (rows in DIR/shards/); then\n"
    "                        bdflat batch --merge DIR\n"
    "  --merge DIR           rebuild results.csv, results.jsonl and summary.md of DIR from all\n"
    "                        its rows (DIR/results.jsonl and DIR/shards/*.jsonl)\n"
    "  --no-thumbnails       no DIR/thumbs/<model>.png   --thumbnail-size PX (default 480)\n"
    "  --quiet               no progress (errors only)\n"
    "  param options: those of 'bdflat param --help-all' (bounds, limits, expert), passed to\n"
    "    every model; the file-valued ones (--reference, --bounds-per-face, --initial-metric)\n"
    "    and the cone-format ones only on list lines. Outputs, threads, --time-limit,\n"
    "    --variant and --cones are the batch's own\n"
    "  Exit code: 0 the batch ran to the end (model failures are rows of the table), 1 the\n"
    "  batch could not run, 2 usage error, 128+signal when stopped (rerun to resume).\n";

int usage_error(const std::string& msg) { return cli::usage_error("batch", msg); }

int fail(const std::string& msg) { return failure("batch", msg); }

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return 1;
}

std::string self_exe() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

bool parse_shard(const std::string& s, int* index, int* count) {
  const auto slash = s.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t a = 0, b = 0;
    *index = std::stoi(s.substr(0, slash), &a);
    *count = std::stoi(s.substr(slash + 1), &b);
    if (a != slash || b != s.size() - slash - 1) return false;
  } catch (...) {
    return false;
  }
  return *count >= 1 && *index >= 1 && *index <= *count;
}

int merge(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) return fail(dir + ": no such directory");
  const RowSet rows = read_rows(dir);
  for (const std::string& w : rows.warnings) std::fprintf(stderr, "bdflat batch: %s\n", w.c_str());
  if (auto st = write_tables(dir, rows, /*compact_jsonl=*/true); !st)
    return fail(st.error().message);
  int flat = 0, not_flat = 0, error = 0;
  for (const auto& [name, row] : rows.current) {
    const std::string s = row.value("status", std::string("error"));
    flat += s == "flat";
    not_flat += s == "not_flat";
    error += s != "flat" && s != "not_flat";
  }
  std::printf(
      "bdflat batch: merged %zu models (%d flat, %d not flat, %d error) into %s/results.csv, "
      "%s/summary.md\n",
      rows.current.size(), flat, not_flat, error, dir.c_str(), dir.c_str());
  return 0;
}

// Forwarded param options in the fixed order of forwarded_param_options().
std::vector<std::string> forwarded_args(const Args& a) {
  std::vector<std::string> out;
  for (const ParamOption& o : forwarded_param_options()) {
    if (!a.has(o.name)) continue;
    out.push_back(o.name);
    if (o.takes_value) out.push_back(*a.get(o.name));
  }
  return out;
}

std::string settings_from(const Args& a, RunnerSettings* s) {
  std::string err;
  if (auto n = a.get_int("--jobs", &err)) s->jobs = static_cast<int>(*n);
  s->options.threads = std::max(1, available_cpus() / std::max(1, s->jobs));
  if (auto n = a.get_int("--threads", &err)) s->options.threads = static_cast<int>(*n);
  if (auto t = a.get_double("--time-limit", &err)) s->options.time_limit_s = *t;
  if (auto g = a.get_double("--kill-grace", &err)) s->options.kill_grace_s = *g;
  if (auto n = a.get_int("--thumbnail-size", &err)) s->thumbnail_px = static_cast<int>(*n);
  if (!err.empty()) return err;
  if (auto v = a.get("--variant")) s->options.variant = *v;
  if (auto sh = a.get("--shard")) {
    if (!parse_shard(*sh, &s->shard_index, &s->shard_count)) {
      return "--shard must be I/N with 1 <= I <= N (got '" + *sh + "')";
    }
  }
  if (auto r = a.get("--retry")) {
    std::stringstream ss(*r);
    for (std::string item; std::getline(ss, item, ',');) s->retry.insert(item);
  }
  s->options.param_args = forwarded_args(a);
  s->thumbnails = !a.has("--no-thumbnails");
  if (a.has("--quiet")) {
    s->progress = ProgressMode::kQuiet;
  } else {
    s->progress = isatty(STDERR_FILENO) ? ProgressMode::kTerminal : ProgressMode::kLines;
  }
  if (auto st = s->validate(); !st) {
    return option_words(st.error().message, {{"jobs must", "--jobs must"},
                                             {"threads must", "--threads must"},
                                             {"time_limit_s", "--time-limit"},
                                             {"kill_grace_s", "--kill-grace"},
                                             {"thumbnail_px", "--thumbnail-size"},
                                             {"retry takes", "--retry takes"},
                                             {"variant must", "--variant must"},
                                             {"shard must", "--shard must"}});
  }
  return "";
}

int run_batch_command(const std::vector<std::string>& argv) {
  ArgSpec spec;
  spec.flags = {"--help", "-h", "--quiet", "--no-thumbnails"};
  spec.options = {"--out",     "--jobs",  "--threads", "--time-limit", "--kill-grace",
                  "--variant", "--retry", "--shard",   "--merge",      "--thumbnail-size"};
  for (const ParamOption& o : forwarded_param_options()) {
    (o.takes_value ? spec.options : spec.flags).insert(o.name);
  }
  Args a;
  std::string err;
  if (!parse_args(argv, spec, &a, &err)) return usage_error(err);
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (auto dir = a.get("--merge")) {
    if (!a.positional.empty()) return usage_error("--merge DIR takes no INPUTS");
    return merge(*dir);
  }
  if (a.positional.empty()) return usage_error("expected INPUTS (meshes, folders or list files)");
  const auto out = a.get("--out");
  if (!out) return usage_error("--out DIR is required");
  RunnerSettings s;
  if (std::string e = settings_from(a, &s); !e.empty()) return usage_error(e);
  s.dir = std::filesystem::absolute(*out).lexically_normal().string();
  if (!s.dir.empty() && s.dir.back() == '/') s.dir.pop_back();
  s.exe = self_exe();

  auto models = collect_models(a.positional);
  if (!models) return fail(models.error().message);
  if (models->empty()) return fail("no meshes (.obj/.off/.ply) in the inputs");
  std::vector<ModelSpec> mine =
      s.shard_count > 0 ? select_shard(*models, s.shard_index, s.shard_count) : *models;
  std::error_code ec;
  std::filesystem::create_directories(s.dir, ec);
  if (ec) return fail(s.dir + ": cannot create: " + ec.message());
  const RowSet existing = read_rows(s.dir);
  for (const std::string& w : existing.warnings)
    std::fprintf(stderr, "bdflat batch: %s\n", w.c_str());
  const Plan plan = plan_runs(mine, existing, s.options, s.retry);

  auto outcome = run_batch(plan, s);
  if (!outcome) return fail(outcome.error().message);
  if (s.shard_count == 0) {
    const RowSet rows = read_rows(s.dir);
    if (auto st = write_tables(s.dir, rows, /*compact_jsonl=*/!outcome->interrupted); !st) {
      return fail(st.error().message);
    }
  }
  if (s.progress != ProgressMode::kQuiet) {
    std::fprintf(
        stderr, "bdflat batch: %d ran (%d flat, %d not flat, %d error), %d skipped%s; %s\n",
        outcome->ran, outcome->flat, outcome->not_flat, outcome->error, plan.skipped,
        outcome->interrupted ? ", stopped by a signal (rerun to resume)" : "",
        s.shard_count > 0 ? ("rows in " + rows_file(s.dir, s.shard_index, s.shard_count)).c_str()
                          : (s.dir + "/results.csv, " + s.dir + "/summary.md").c_str());
  }
  return outcome->interrupted ? 128 + outcome->stop_signal : 0;
}

const RegisterCommand kRegister("batch",
                                Command{"run param over many models into a results table",
                                        run_batch_command});

}  // namespace
}  // namespace bdflat::cli
