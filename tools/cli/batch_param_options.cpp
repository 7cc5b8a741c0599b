// Tables of param options for batch runs (see batch_param_options.h). A test compares them
// with `bdflat param --help-all`, so a new param option cannot be forgotten here.
#include "batch_param_options.h"

namespace bdflat::cli {

const std::vector<ParamOption>& forwarded_param_options() {
  static const std::vector<ParamOption> kOptions{{"--max-sigma", true},
                                                 {"--min-sigma", true},
                                                 {"--max-k", true},
                                                 {"--hard-curvature", false},
                                                 {"--max-iterations", true},
                                                 {"--no-cetm", false},
                                                 {"--no-least-change", false},
                                                 {"--least-change-max-energy-growth", true},
                                                 {"--subproblem-tol", true},
                                                 {"--subproblem-tol-factor", true},
                                                 {"--subproblem-max-iter", true},
                                                 {"--ipm-warm-start", true},
                                                 {"--cetm-threshold", true},
                                                 {"--endgame-threshold", true},
                                                 {"--endgame-lambda", true},
                                                 {"--endgame-stall-steps", true},
                                                 {"--endgame-stall-fraction", true},
                                                 {"--cetm-max-energy-growth", true},
                                                 {"--no-cetm-fallback", false},
                                                 {"--no-flat-descent", false},
                                                 {"--polish", false},
                                                 {"--curvature-equality", false},
                                                 {"--cetm-below", true},
                                                 {"--min-change-below", true},
                                                 {"--min-change-curvature-weight", true},
                                                 {"--proximal-weight", true},
                                                 {"--stall-steps", true},
                                                 {"--stall-fraction", true},
                                                 {"--uv-normalize", false},
                                                 {"--triangulate", false},
                                                 {"--auto-cones", false},
                                                 {"--cone-sigma", true},
                                                 {"--max-cones", true},
                                                 {"--cone-quantum", true},
                                                 {"--cone-angles", true},
                                                 {"--cone-prune", false}};
  return kOptions;
}

const std::vector<ParamOption>& per_model_param_options() {
  static const std::vector<ParamOption> kOptions{
      {"--reference", true},        {"--bounds-per-face", true},  {"--initial-metric", true},
      {"--cones-one-based", false}, {"--cones-curvature", false}, {"--cones-renormalize", false},
      {"--cones-format", true},     {"--cones-tolerance", true}};
  return kOptions;
}

const std::vector<std::string>& batch_controlled_param_options() {
  static const std::vector<std::string> kOptions{
      "-o",        "--report", "--quiet",       "--threads",    "--time-limit",
      "--variant", "--cones",  "--save-metric", "--save-cones", "--dump-socp",
      "--help",    "-h",       "--help-all"};
  return kOptions;
}

const ParamOption* find_param_option(const std::string& name, bool per_model) {
  for (const ParamOption& o : forwarded_param_options()) {
    if (o.name == name) return &o;
  }
  if (per_model) {
    for (const ParamOption& o : per_model_param_options()) {
      if (o.name == name) return &o;
    }
  }
  return nullptr;
}

}  // namespace bdflat::cli
