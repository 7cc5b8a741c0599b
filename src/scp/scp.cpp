// The SCP loop of [CLW16 §7.2] with the CETM finisher of [§8.2]. Reads like the algorithm:
//   repeat: flat? → stop;  error < 1°? → CETM;  linearize at e_l; solve the SOCP → e*;
//           e_{l+1} = e_l + s(e* − e_l), s = 1, ½, ¼, … the first that lowers ‖K − K0‖∞.
#include "scp/scp.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "kernels/timer.h"
#include "scp/loop.h"

namespace bdflat::scp {

double curvature_error(const mesh::Topology& topo,
                       const Eigen::VectorXd& e,
                       const Eigen::VectorXd& target_curvature,
                       const std::vector<uint8_t>& constrained) {
  return curvature::max_curvature_error(topo, e, target_curvature, constrained);
}

using detail::fmt;

namespace {

// Settings::initial_metric: one finite positive value per edge, a valid metric, inside the
// bounds of the variant (up to bound_tol_rel), so every iterate stays in the bounded set.
bdflat::Status check_start(const variants::ProblemBuilder& b,
                           const Settings& s,
                           const mesh::Topology& topo) {
  const Eigen::VectorXd& x = s.initial_metric;
  auto bad = [](const std::string& m) {
    return make_error(ErrorCode::kInvalidArgument, "scp.initial_metric: " + m);
  };
  if (x.size() != topo.num_edges) {
    return bad(std::to_string(x.size()) + " values for " + std::to_string(topo.num_edges) +
               " edges");
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !(x[i] > 0.0)) {
      return bad("edge " + std::to_string(i) + " has squared length " + fmt(x[i]) +
                 " (must be finite and > 0)");
    }
  }
  if (!curvature::check_metric(topo, x)) {
    return bad("not a valid metric (a face breaks the triangle inequality)");
  }
  if (const double v = b.max_bound_violation(x); v > s.bound_tol_rel) {
    return bad("outside the bounds of variant " +
               std::string(variants::to_string(s.builder.variant)) + " (relative violation " +
               fmt(v) + " > " + fmt(s.bound_tol_rel) + ")");
  }
  return ok();
}

}  // namespace

Expected<Summary> minimize(variants::BuilderInput input,
                           const Settings& settings,
                           const ProgressCallback& progress) {
  if (auto st = settings.validate(); !st) return st.error();
  auto built = variants::ProblemBuilder::create(std::move(input), settings.builder);
  if (!built) return built.error();
  variants::ProblemBuilder& builder = *built;
  const mesh::Topology& topo = *builder.input().topology;
  const bool warm = settings.initial_metric.size() > 0;
  if (warm) {
    if (auto st = check_start(builder, settings, topo); !st) return st.error();
  }
  kernels::Timer timer;
  Summary sum;
  detail::Loop loop(settings, builder, progress, sum, timer,
                    warm ? settings.initial_metric : builder.input().e0);
  loop.err = loop.error_of(loop.e);
  loop.find_anchor();
  if (!warm) loop.scale_start_into_bounds();
  if (settings.record_iterates) sum.iterates.push_back(loop.e);
  sum.initial_curvature_error = loop.err;
  sum.initial_energy = builder.energy(loop.e);
  const double err_e0 = warm ? loop.error_of(builder.input().e0) : loop.err;
  loop.cetm_gate = std::min(settings.cetm_threshold, settings.cetm_threshold_rel * err_e0);
  loop.stall_gate = settings.cetm_threshold;
  loop.least_change_gate = settings.cetm_threshold_rel * err_e0;
  bool running = true;
  while (running) {
    // Flat counts only inside the bounds: a flat start that breaks them (and that no uniform
    // scale brings inside) goes on to the SCP steps, whose points are inside.
    if (loop.err <= settings.flat_tol_abs &&
        !(builder.max_bound_violation(loop.e) > settings.bound_tol_rel)) {
      sum.reason = StopReason::kFlat;
      sum.message = "curvature error " + fmt(loop.err) + " <= " + fmt(settings.flat_tol_abs);
      break;
    }
    if (settings.should_stop && settings.should_stop()) {
      sum.reason = StopReason::kStopped;
      sum.message =
          "stopped by should_stop before SCP iteration " + std::to_string(sum.iterations + 1);
      break;
    }
    if (loop.try_finishers()) continue;
    if (sum.iterations >= settings.max_iterations) {
      sum.reason = StopReason::kMaxIterations;
      sum.message = "max_iterations " + std::to_string(settings.max_iterations) + " reached";
      break;
    }
    if (timer.seconds() >= settings.time_limit_s) {
      sum.reason = StopReason::kTimeLimit;
      sum.message = "time limit " + fmt(settings.time_limit_s) + " s reached";
      break;
    }
    auto ok_step = loop.step();
    if (!ok_step) return ok_step.error();
    running = *ok_step;
  }
  sum.status = sum.reason == StopReason::kFlat            ? Status::kFlat
               : sum.reason == StopReason::kSolverFailure ? Status::kError
                                                          : Status::kNotFlat;
  sum.finisher = sum.status == Status::kFlat ? loop.last_step : Finisher::kNone;
  loop.finish_not_flat();  // the fallback and the flat descent (flat_descent.cpp)
  if (sum.status == Status::kFlat) loop.polish_to_floor();
  sum.final_curvature_error = loop.err;
  sum.final_energy = builder.energy(loop.e);
  sum.e = std::move(loop.e);
  sum.seconds = timer.seconds();
  return sum;
}

}  // namespace bdflat::scp
