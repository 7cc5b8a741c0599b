// The V1 run that names the tightest meetable bound; see tightest_bound.h.
#include "pipeline/tightest_bound.h"

#include <cmath>
#include <cstdio>

#include "pipeline/pipeline.h"

namespace bdflat::pipeline {

bool wants_tightest_bound(const Settings& s,
                          const std::vector<variants::FaceBounds>& bounds,
                          const scp::Summary& sum) {
  if (!s.suggest_tightest_bound || sum.reason != scp::StopReason::kNoProgress) return false;
  for (const variants::FaceBounds& b : bounds) {
    if (b.has_sigma_a() || b.has_sigma_b() || b.has_k()) return true;
  }
  return false;
}

TightestBound tightest_bound(const scp::ProgressCallback& progress,
                             variants::BuilderInput in,
                             const Settings& s,
                             double time_left_s) {
  TightestBound t;
  if (!(time_left_s > 0.0)) {
    t.message = "no time left for the V1 run that names the tightest bound";
    return t;
  }
  const mesh::Topology& topo = *in.topology;
  auto bounds = variants::effective_bounds(variants::Variant::kV1, {}, topo.num_faces);
  if (!bounds) return t;
  in.bounds = std::move(*bounds);
  in.reference.clear();
  const Eigen::VectorXd e0 = in.e0;
  scp::Settings v1 = s.scp;
  v1.builder.variant = variants::Variant::kV1;
  v1.initial_metric = Eigen::VectorXd();
  v1.time_limit_s = time_left_s;
  // Its rows go to the run's progress, marked (IterationRecord::tightest_bound_run).
  scp::ProgressCallback marked;
  if (progress) {
    marked = [&progress](const scp::IterationRecord& r) {
      scp::IterationRecord m = r;
      m.tightest_bound_run = true;
      progress(m);
    };
  }
  auto sum = scp::minimize(std::move(in), v1, marked);
  if (!sum) {
    t.message = "the V1 run could not start: " + sum.error().message;
    return t;
  }
  t.computed = true;
  t.v1_status = sum->status;
  t.scp_iterations = sum->iterations;
  t.seconds = sum->seconds;
  char buf[256];
  if (sum->status == scp::Status::kFlat) {
    const DistortionStats d = distortion_stats(topo, e0, sum->e);
    t.max_sqrt_tau = d.sqrt_tau.max;
    t.max_conformal = (1.0 + d.k.max) / (1.0 - d.k.max);  // K = σa/σb from k = (K−1)/(K+1)
    std::snprintf(buf, sizeof buf,
                  "the tightest symmetric bound a flat metric meets with these cones is max "
                  "sqrt(tau) = %.4g (the V1 result: --max-sigma %.4g --min-sigma %.4g; its max "
                  "sigma_a/sigma_b is %.4g)",
                  t.max_sqrt_tau, t.max_sqrt_tau, 1.0 / t.max_sqrt_tau, t.max_conformal);
  } else {
    std::snprintf(buf, sizeof buf,
                  "the V1 run without bounds did not become flat either (%s, %d SCP "
                  "iterations): no bound could be named",
                  scp::to_string(sum->reason), sum->iterations);
  }
  t.message = buf;
  return t;
}

}  // namespace bdflat::pipeline
