// The batch loop: which models to run (resume: skip those whose current row has the same
// settings hash, unless its status is in the retry set), then up to `jobs` child processes
// at once, each under its own time limit, a row appended when each ends, the tables
// rewritten (unsharded runs), a thumbnail per model. SIGINT / SIGTERM stop the batch: no
// new models, the running ones get SIGTERM and no row (a rerun runs them again).
#pragma once

#include <set>
#include <string>
#include <vector>

#include "batch_inputs.h"
#include "batch_job.h"
#include "batch_progress.h"
#include "batch_table.h"
#include "kernels/expected.h"

namespace bdflat::cli {

struct RunnerSettings {
  std::string dir;  // DIR (absolute)
  std::string exe;  // the bdflat executable for the children
  BatchOptions options;
  int jobs = 1;         // concurrent children
  int shard_index = 0;  // 1-based; shard_count 0: unsharded
  int shard_count = 0;
  bool thumbnails = true;  // DIR/thumbs/<name>.png per model with an output
  int thumbnail_px = 480;
  ProgressMode progress = ProgressMode::kLines;
  std::set<std::string> retry;  // statuses to rerun even with the same settings

  // options, jobs in [1, 1024], 1 <= shard_index <= shard_count (or both 0), thumbnail_px
  // in [200, 8000], retry statuses among flat / not_flat / error.
  [[nodiscard]] Status validate() const;
};

struct Plan {
  std::vector<ModelSpec> run;
  int skipped = 0;
};
Plan plan_runs(const std::vector<ModelSpec>& models,
               const RowSet& rows,
               const BatchOptions& options,
               const std::set<std::string>& retry);

struct RunnerOutcome {
  int ran = 0;
  int flat = 0;
  int not_flat = 0;
  int error = 0;
  bool interrupted = false;
  int stop_signal = 0;  // SIGINT or SIGTERM when interrupted
};

// Errors: kIo (DIR or the rows file not writable).
Expected<RunnerOutcome> run_batch(const Plan& plan, const RunnerSettings& settings);

}  // namespace bdflat::cli
