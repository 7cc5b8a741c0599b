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
// free) when none were given. Errors: placement failures (cone_placement.h).
[[nodiscard]] Expected<AutoConeOutcome> place_auto_cones(const mesh::Mesh& mesh,
                                                         const mesh::Topology& topo,
                                                         const std::vector<double>& given_theta,
                                                         const cone_placement::Settings& settings);

// Leaves the placed cones' angles to the parametrization: their targets become free (NaN), so
// the variant's optimization chooses them with the metric; they stay cones of the map, at
// the angles Report::final_targets gives. Marks the report ("angles": "optimized").
void free_placed_cone_angles(AutoConeOutcome* placed);

// The report object with "final_angles": [vertex, angle] of each placed cone in the map.
[[nodiscard]] nlohmann::json cone_report_with_final_angles(
    const AutoConeOutcome& placed, const std::vector<double>& final_targets);

}  // namespace bdflat::pipeline
