// Results-table rows (see batch_row.h).
#include "batch_row.h"

#include <cmath>
#include <cstdio>

namespace bdflat::cli {
namespace {

using nlohmann::json;

// report[a][b]... or null.
json at(const json& j, std::initializer_list<const char*> keys) {
  const json* p = &j;
  for (const char* k : keys) {
    if (!p->is_object()) return nullptr;
    auto it = p->find(k);
    if (it == p->end()) return nullptr;
    p = &*it;
  }
  return *p;
}

}  // namespace

const std::vector<std::string>& row_columns() {
  static const std::vector<std::string> kColumns{"name",
                                                 "mesh",
                                                 "cones",
                                                 "variant",
                                                 "status",
                                                 "stop_reason",
                                                 "finisher",
                                                 "message",
                                                 "vertices",
                                                 "faces",
                                                 "genus",
                                                 "boundary_loops",
                                                 "components",
                                                 "num_cones",
                                                 "scp_iterations",
                                                 "ipm_iterations",
                                                 "final_curvature_error",
                                                 "max_sqrt_tau",
                                                 "mean_sqrt_tau",
                                                 "max_k",
                                                 "mean_k",
                                                 "flips",
                                                 "worst_angle_error",
                                                 "factor_retries",
                                                 "best_iterate_returns",
                                                 "exact_resolves",
                                                 "kkt_path_switches",
                                                 "unusable_subproblems",
                                                 "tightest_max_sqrt_tau",
                                                 "total_s",
                                                 "scp_s",
                                                 "cetm_s",
                                                 "ipm_s",
                                                 "cut_s",
                                                 "layout_s",
                                                 "stats_s",
                                                 "wall_s",
                                                 "peak_memory_mb",
                                                 "exit_code",
                                                 "signal",
                                                 "threads",
                                                 "threads_used",
                                                 "output",
                                                 "report",
                                                 "log",
                                                 "thumbnail",
                                                 "args",
                                                 "settings_hash",
                                                 "host",
                                                 "shard",
                                                 "finished_at"};
  return kColumns;
}

json make_row(const ModelSpec& model,
              const BatchOptions& options,
              const JobPaths& paths,
              const RunFacts& facts,
              const std::optional<json>& report,
              const std::optional<json>& info) {
  json row = json::object();
  for (const std::string& c : row_columns()) row[c] = nullptr;
  row["name"] = model.name;
  row["mesh"] = model.mesh;
  row["cones"] = model.cones;
  row["variant"] = options.variant;
  row["args"] = join_args(result_args(model, options));
  row["settings_hash"] = settings_hash(model, options);
  row["threads"] = options.threads;
  row["log"] = paths.log;
  row["host"] = facts.host;
  row["shard"] = facts.shard;
  row["finished_at"] = facts.finished_at;
  row["wall_s"] = facts.wall_s;
  row["peak_memory_mb"] = facts.exit.peak_rss_mb;
  row["exit_code"] = facts.exit.exited ? json(facts.exit.exit_code) : json(nullptr);
  row["signal"] =
      facts.exit.term_signal ? json(signal_name(facts.exit.term_signal)) : json(nullptr);

  if (report) {
    const json& r = *report;
    row["status"] = at(r, {"status"});
    row["message"] = at(r, {"message"});
    row["stop_reason"] = at(r, {"scp", "stop_reason"});
    row["finisher"] = at(r, {"scp", "finisher"});
    row["variant"] = at(r, {"settings", "variant"}).is_null() ? json(options.variant)
                                                              : at(r, {"settings", "variant"});
    for (const char* k : {"vertices", "faces", "genus", "boundary_loops", "components"}) {
      row[k] = at(r, {"input", k});
    }
    row["num_cones"] = at(r, {"cones"});
    row["scp_iterations"] = at(r, {"scp", "iterations"});
    row["ipm_iterations"] = at(r, {"scp", "ipm_iterations"});
    row["final_curvature_error"] = at(r, {"scp", "final_curvature_error"});
    row["max_sqrt_tau"] = at(r, {"distortion", "sqrt_tau", "max"});
    row["mean_sqrt_tau"] = at(r, {"distortion", "sqrt_tau", "mean"});
    row["max_k"] = at(r, {"distortion", "k", "max"});
    row["mean_k"] = at(r, {"distortion", "k", "mean"});
    row["flips"] = at(r, {"flips"});
    row["worst_angle_error"] = at(r, {"worst_angle_error"});
    // The solver's fallbacks (scp.solver_events) and, when the bounds stopped the run, the
    // tightest bound that can be met (its max sqrt(tau)).
    for (const char* k : {"factor_retries", "best_iterate_returns", "exact_resolves",
                          "kkt_path_switches", "unusable_subproblems"}) {
      row[k] = at(r, {"scp", "solver_events", k});
    }
    row["tightest_max_sqrt_tau"] = at(r, {"tightest_bound", "max_sqrt_tau"});
    row["threads_used"] = at(r, {"threads_used"});
    for (const char* k : {"total_s", "scp_s", "cetm_s", "ipm_s", "cut_s", "layout_s", "stats_s"}) {
      row[k] = at(r, {"timings", k});
    }
    row["output"] = at(r, {"output"});
    row["report"] = paths.report;
  } else {
    row["status"] = "error";
    row["message"] = facts.log_first_line.empty() ? "no report written" : facts.log_first_line;
  }
  if (info) {  // topology the report did not give (no report, or an input error's)
    for (const char* k : {"vertices", "faces", "genus", "boundary_loops", "components"}) {
      if (!row.contains(k) || row[k].is_null()) row[k] = at(*info, {k});
    }
  }
  // The process outcome overrides: a crash, a kill or an exit code that contradicts the report.
  if (facts.killed_for_time) {
    row["status"] = "error";
    row["stop_reason"] = "killed";
    row["message"] =
        "killed after the time limit + " + std::to_string(static_cast<int>(options.kill_grace_s)) +
        " s grace (" +
        (facts.exit.term_signal ? signal_name(facts.exit.term_signal) : std::string("exited")) +
        ")";
  } else if (!facts.exit.exited) {
    row["status"] = "error";
    row["message"] = "killed by " + signal_name(facts.exit.term_signal) +
                     (facts.log_first_line.empty() ? "" : ": " + facts.log_first_line);
  } else if (report && facts.exit.exit_code != 0 && row["status"] == "flat") {
    row["status"] = "error";
    row["message"] = "exit code " + std::to_string(facts.exit.exit_code) + " with a flat report";
  }
  return row;
}

std::string csv_field(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
  }
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace bdflat::cli
