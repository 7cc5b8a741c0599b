// The automatic-cone step of a run, shared by `bdflat param --auto-cones`, `bdflat cones`
// and the library (Options::auto_cones): place cones on (mesh, given targets) by
// cone_placement::place_cones, the report object "cone_placement", and the choice of who
// sets the placed cones' angles (the placement, or the variant's optimization: free targets).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include "cone_placement/cone_placement.h"
#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"

namespace bdflat::pipeline {

struct AutoConeOutcome {
  std::vector<double> theta_hat;            // given targets plus the placed cones (NaN = free)
  std::vector<cone_placement::Cone> cones;  // the placed cones with the placement's angles
  nlohmann::json report;                    // cones, angles, stop reason, seconds, ...
};

// given_theta: the given targets (NaN = free), or per-vertex defaults (interior 2π, boundary
// free) when none were given. optimize_angles: the placed cones' targets in theta_hat are
// free (NaN), so the variant's optimization chooses their angles with the metric (they stay
// cones of the map, at the angles Report::final_targets gives; report "angles": "optimized");
// else they are the placement's angles ("placed"). Errors: placement failures
// (cone_placement.h).
[[nodiscard]] Expected<AutoConeOutcome> place_auto_cones(const mesh::Mesh& mesh,
                                                         const mesh::Topology& topo,
                                                         const std::vector<double>& given_theta,
                                                         const cone_placement::Settings& settings,
                                                         bool optimize_angles);

// The report object with "final_angles": [vertex, angle] of each placed cone in the map.
[[nodiscard]] nlohmann::json cone_report_with_final_angles(
    const AutoConeOutcome& placed, const std::vector<double>& final_targets);

}  // namespace bdflat::pipeline
