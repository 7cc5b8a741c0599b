// One model's run in a batch: the output paths under DIR, the `bdflat param` command line
// of its child process, and the settings hash that decides whether a rerun can skip it
// (mesh, cone file and flags, param options, variant and time limit; not the thread count,
// which never changes results).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "batch_inputs.h"
#include "kernels/expected.h"

namespace bdflat::cli {

struct BatchOptions {
  std::string variant = "v1";           // passed to param as --variant
  std::vector<std::string> param_args;  // further param options, verbatim
  std::optional<double> time_limit_s;   // param --time-limit, and the kill deadline
  double kill_grace_s = 60;             // SIGTERM this long after the time limit
  int threads = 1;                      // param --threads per child

  // variant v1..v5, time limit > 0, grace >= 0, threads >= 1; names the first bad field.
  [[nodiscard]] Status validate() const;
};

struct JobPaths {
  std::string output;     // DIR/models/<name>.obj (param writes <name>.not_flat.obj if not flat)
  std::string report;     // DIR/models/<name>.json
  std::string log;        // DIR/models/<name>.log (child stdout + stderr)
  std::string thumbnail;  // DIR/thumbs/<name>.png
};
JobPaths job_paths(const std::string& dir, const ModelSpec& model);

// The param options that define the result (everything but paths of outputs, --quiet and
// --threads), in order: cones, cone flags, variant, time limit, batch options, line options.
std::vector<std::string> result_args(const ModelSpec& model, const BatchOptions& options);

// argv of the child: exe param MESH <result_args> -o .. --report .. --quiet --threads N.
std::vector<std::string> param_command(const std::string& exe,
                                       const ModelSpec& model,
                                       const BatchOptions& options,
                                       const JobPaths& paths);

// 16 hex digits (FNV-1a 64) of the mesh path and result_args.
std::string settings_hash(const ModelSpec& model, const BatchOptions& options);

// For messages and the row: the arguments joined with spaces.
std::string join_args(const std::vector<std::string>& args);

}  // namespace bdflat::cli
