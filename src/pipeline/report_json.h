// JSON form of a pipeline::Report (nlohmann/json). Top-level "summary" holds the
// answer in one place (status, stop_reason, finisher, curvature_error_deg, max/mean sqrt_tau
// and k, flips, scp_iterations, ipm_iterations, seconds, message); then "status", "message",
// effective "settings", per-iteration log, "scp", "distortion", flips, worst angle error,
// layout checks and timings by stage. Objects for things that did not happen are left out
// (scp.cetm_fallback only when a fallback metric was kept). Non-finite numbers are null.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/pipeline.h"

namespace bdflat::pipeline {

[[nodiscard]] nlohmann::json settings_json(const Settings& s);
[[nodiscard]] nlohmann::json report_json(const Report& r);

// What a run was given and where its result went, for the report of `bdflat param` and of
// the library call: the same keys in both.
struct RunInputs {
  std::string mesh_path;   // "" when the mesh came from memory
  std::string cones_path;  // "" without a cone file
  std::string output;      // the UV OBJ written ("" when none)
  // How the cone file was read (io::describe_convention) and its warnings; "" / empty
  // without a cone file.
  std::string cones_convention = {};
  std::vector<std::string> cone_warnings = {};
};

// report_json(r) plus "input" (paths, cone convention and warnings, topology counts),
// "output" and "targets": the cones of the map (Report::final_targets: the targets used,
// free interior vertices at their final angles), the non-2pi ones only, as
// {"vertex": v, "angle": radians} objects (tools/run_dataset.sh turns them into the
// `index angle` lines of verify_uv.py --cones).
[[nodiscard]] nlohmann::json report_json(const Report& r,
                                         const mesh::Topology& topo,
                                         const RunInputs& inputs);

// The report of a run that stopped on its input before any work (unreadable or invalid cones,
// Gauss-Bonnet, bad bounds file): "status" "error", the message, the settings and the
// inputs, no results. Same key paths as a full report for what it has.
[[nodiscard]] nlohmann::json error_report_json(const std::string& message,
                                               const Settings& settings,
                                               const RunInputs& inputs);

}  // namespace bdflat::pipeline
