// When the distortion bounds of a run cannot be met together with the cones, the report
// names the tightest isometric bound that can: the V1 result on the same mesh and cones.
// V1 minimizes max τ = max(σa², 1/σb²) with no bounds [CLW16 §6.2.2, §8.1], so its
// max √τ = T is the smallest symmetric bound σa ≤ T, σb ≥ 1/T that a flat metric reaches here
// (as far as SCP finds the optimum), and no pair of bounds tighter than it on both sides can
// be met.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "scp/scp.h"
#include "variants/problem_builder.h"

namespace bdflat::pipeline {

struct Settings;

struct TightestBound {
  bool computed = false;  // a V1 run was made (see wants_tightest_bound())
  scp::Status v1_status = scp::Status::kError;
  double max_sqrt_tau = std::numeric_limits<double>::quiet_NaN();   // T of the V1 result
  double max_conformal = std::numeric_limits<double>::quiet_NaN();  // its max K = σa/σb
  int32_t scp_iterations = 0;
  double seconds = 0;
  std::string message;  // one sentence for the report and the CLI
};

// A run that stopped because no step inside its bounds lowered the curvature error
// (StopReason::kNoProgress) with bounds in force (the user's, or the variant's own).
[[nodiscard]] bool wants_tightest_bound(const Settings& s,
                                        const std::vector<variants::FaceBounds>& bounds,
                                        const scp::Summary& sum);

// Runs V1 without bounds from `in` (its bounds are replaced) within `time_left_s` seconds,
// with the run's stop hook; the result's numbers are relative to in.e0.
[[nodiscard]] TightestBound tightest_bound(const scp::ProgressCallback& progress,
                                           variants::BuilderInput in,
                                           const Settings& s,
                                           double time_left_s);

}  // namespace bdflat::pipeline
