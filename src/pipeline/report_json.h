// JSON form of a pipeline::Report (nlohmann/json): effective settings, per-iteration log,
// distortion statistics, flips, worst angle error, timings by stage and "status"
// ("flat" | "not_flat" | "error"). Non-finite numbers are written as null.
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
};

// report_json(r) plus "input" (paths and topology counts), "output" and "targets": the
// targets actually used, the non-2pi ones only, as [vertex, angle] pairs (what
// verify_uv.py --cones needs).
[[nodiscard]] nlohmann::json report_json(const Report& r,
                                         const mesh::Topology& topo,
                                         const std::vector<double>& theta_hat,
                                         const RunInputs& inputs);

}  // namespace bdflat::pipeline
