// Cone pruning (ours; bench/RESULTS.md "Cone pruning", issue 18): better positions for the
// placed cones at the same count, chosen by the variant itself. The greedy placement
// (cone_placement.h) ranks vertices by the conformal scale factor, which does not predict
// what the variant makes of a cone set (penner-closed-myles/holes3: 23 greedy cones give
// V1 max √τ 1.262, its 24 MIQ cones 1.200). Pruning places more cones, lets the variant
// choose all their angles (free targets), keeps those whose final angles are farthest from
// flat, and repeats from that metric down to the plain placement's count N:
//   candidates C = the greedy's first 2N cones; rounds with C (N/C)^(k/3) free cones,
//   k = 0, 1, 2 (each a full run of the variant, warm-started from the previous round's
//   metric); the caller's own run with the N kept cones is the last.
// Measured (V1, 13 runs): holes3 with 23 cones 1.262 -> 1.138, eight with 7: 1.360 -> 1.305,
// elk -3.2%, knot1 with 11 +1.8%, kitten with 16 +1.4%; 2 candidates per cone and 3 rounds
// were better than 2 rounds (elk 1.997: a cut of 85 -> 60 cones at once went wrong) or 3
// candidates per cone (holes3 1.170, eight 1.345).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"
#include "pipeline/auto_cones.h"
#include "pipeline/pipeline.h"

namespace bdflat::pipeline {

// C = kPruneCandidateFactor · N candidate cones (fewer if the mesh has fewer eligible
// vertices).
inline constexpr int32_t kPruneCandidateFactor = 2;
inline constexpr int32_t kPruneRounds = 3;  // rounds before the caller's run
// The rounds stop once they have used this share of Settings::scp.time_limit_s (the plain
// placement is then used), so the last run keeps the rest: penner focal-octa spent its whole
// 300 s in two rounds of 236 and 187 free cones and ended not flat.
inline constexpr double kPruneTimeShare = 0.5;

struct PrunedCones {
  // The outcome for the last run: theta_hat with the N kept cones free, cones = the kept
  // ones (their placement angles), report = the candidates' placement with "pruning".
  AutoConeOutcome placed;
  Eigen::VectorXd initial_metric;  // the last round's metric: the warm start (empty: none)
  double seconds = 0;              // placement and rounds
};

// Reports the start of each round (for the CLI's progress), e.g.
// "cone pruning: round 1 of 3, 46 free cones (23 kept at the end)".
using PruneNote = std::function<void(const std::string&)>;

// first: the plain placement (place_auto_cones with optimize_angles; its count is N).
// settings: the run's settings (the rounds use at most kPruneTimeShare of its time limit; the
// returned seconds are to be taken off it for the last run). With N = 0 or no more eligible
// vertices, first is returned as it is. A round that fails (an error, not a non-flat result) ends
// the pruning: first is returned, the report says why. Errors: only from the placement.
[[nodiscard]] Expected<PrunedCones> prune_auto_cones(const mesh::Mesh& mesh,
                                                     const mesh::Topology& topo,
                                                     const std::vector<double>& given_theta,
                                                     const cone_placement::Settings& placement,
                                                     const AutoConeOutcome& first,
                                                     const Settings& settings,
                                                     const scp::ProgressCallback& progress = {},
                                                     const PruneNote& note = {});

// The last run's settings after pruning: its warm start (when the rounds left one) and the
// time limit less the pruning's seconds (at least 1 ms, a valid limit: that run then stops at
// once, not flat). The CLI and the library both call this.
void use_pruned_start(const PrunedCones& pruned, Settings* settings);

// The `keep` of `candidates` whose angles in final_targets are farthest from flat (ties: the
// earlier candidate), at least one per mesh component that has candidates, in the order of
// `candidates`. Exposed for the tests.
[[nodiscard]] std::vector<mesh::Index> keep_least_flat(const mesh::Topology& topo,
                                                       const std::vector<mesh::Index>& candidates,
                                                       const std::vector<double>& final_targets,
                                                       size_t keep);

}  // namespace bdflat::pipeline
