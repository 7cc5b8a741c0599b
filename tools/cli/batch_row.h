// One row of the batch results table: a flat JSON object per model, built from the child's
// `param --report` JSON (status, stop reason, iterations, distortion, timings, topology)
// and its process exit (peak memory, signal). Columns are fixed (row_columns()) and every
// row has all of them (null where unknown), so results.csv is a plain projection.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "batch_job.h"
#include "batch_process.h"

namespace bdflat::cli {

// In table order: name, mesh, cones, variant, status, stop_reason, finisher, vertices,
// faces, genus, boundary_loops, ..., peak_memory_mb, max/mean sqrt_tau and k, flips,
// worst_angle_error, the solver fallbacks (factor_retries ... unusable_subproblems),
// tightest_max_sqrt_tau, threads_used, output, ... settings_hash, finished_at.
const std::vector<std::string>& row_columns();

struct RunFacts {  // what the batch itself knows about the run
  ChildExit exit;
  double wall_s = 0;
  bool killed_for_time = false;  // overran time limit + grace; SIGTERM (then SIGKILL) sent
  std::string host;
  std::string shard;           // "I/N" or ""
  std::string finished_at;     // UTC, "2026-01-31T12:00:00.123Z" (orders rows of a model)
  std::string log_first_line;  // first non-empty line of the child's log
};

// report: the parsed --report JSON if param wrote one (nullopt: it failed before that);
// info: `bdflat info MESH --json` output for rows without a report (may be nullopt too).
nlohmann::json make_row(const ModelSpec& model,
                        const BatchOptions& options,
                        const JobPaths& paths,
                        const RunFacts& facts,
                        const std::optional<nlohmann::json>& report,
                        const std::optional<nlohmann::json>& info);

// CSV field of one JSON value: numbers with %.6g (integers as such), strings quoted when
// they hold a comma, quote or newline, null as empty.
std::string csv_field(const nlohmann::json& v);

}  // namespace bdflat::cli
