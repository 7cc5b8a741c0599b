// Solver::solve: the algorithm box. Each iteration: residuals and stopping predicates,
// NT scaling, KKT factorization, constant (tau) solve, affine step, sigma =
// (1 - alpha_aff)^3, combined Mehrotra step, step to 0.99 of the boundary. The best
// iterate (smallest max(pres, dres, gap_rel)) is kept and returned when the loop stops
// without converging; it may still meet the reduced tolerances (kAlmostSolved).
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "ipm/solver_impl.h"
#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {
namespace {

// Iterations without progress -> stop. Progress is a better iterate (merit) OR one of
// pres, dres, |gap|, mu falling below kStallFactor times its value at the last progress.
// The merit max(pres, dres, gap_rel) is not monotone on healthy runs (gap_rel grows when
// |dcost| shrinks faster than the gap, and early on the gap grows while pres and mu
// fall); a merit-only rule stopped such runs after ~10 iterations. 20, not 10: SCP step 8 of
// penner-closed-myles/pegaso (V1, --trust-region; 46.5K variables) falls by ~6.5% per
// iteration from iteration 14 on (pcost 1.1e4 -> 5.7e3 in 10 iterations, no halving yet) and
// was stopped at 24; allowed 20 it is solved at 1e-8 in 46 (pcost 16.55).
constexpr int32_t kMaxStall = 20;
constexpr double kStallFactor = 0.5;

bool made_progress(const Metrics& mt, std::array<double, 4>& ref) {
  const std::array<double, 4> now = {mt.pres, mt.dres, mt.gap, mt.mu};
  bool progress = false;
  for (size_t i = 0; i < now.size(); ++i) {
    if (now[i] <= kStallFactor * ref[i]) progress = true;
  }
  if (progress) {
    for (size_t i = 0; i < now.size(); ++i) ref[i] = std::min(ref[i], now[i]);
  }
  return progress;
}

std::string describe(const char* what, const Metrics& mt) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s: pcost %.10g, dcost %.10g, gap %.2e (rel %.2e), pres %.2e, dres %.2e", what,
                mt.pcost, mt.dcost, mt.gap, mt.gap_rel, mt.pres, mt.dres);
  return buf;
}

std::string describe_certificate(const char* what, double residual) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%s: normalized certificate residual %.2e", what, residual);
  return buf;
}

void print_header(const Problem& p, int32_t socs, const Result& res) {
  std::printf("ipm: n %d, m %d, p %d, cones %d, dense columns %d, nnz(L) %.3g\n", p.num_variables(),
              static_cast<int>(p.G.rows()), static_cast<int>(p.A.rows()), socs,
              res.num_dense_columns, res.factor_nonzeros);
  std::printf(
      "it   pcost            dcost            gap       pres      dres      mu        "
      "sigma  alpha  k/t      ref\n");
}

void print_iteration(const IterationInfo& i) {
  std::printf("%3d  %+.8e  %+.8e  %.2e  %.2e  %.2e  %.2e  %.3f  %.3f  %.1e  %d\n", i.iter, i.pcost,
              i.dcost, i.gap, i.pres, i.dres, i.mu, i.sigma, i.alpha, i.kappa / i.tau,
              i.refine_steps);
}

bool finite(const Iterate& it) {
  return it.x.allFinite() && it.y.allFinite() && it.z.allFinite() && it.s.allFinite() &&
         std::isfinite(it.tau) && std::isfinite(it.kappa) && it.tau > 0.0;
}

bool stop(LoopState& st, Status status, std::string message) {
  st.status = status;
  st.message = std::move(message);
  return true;
}

}  // namespace

bool Solver::Impl::check_termination(const Metrics& mt, double elapsed, LoopState& st) const {
  const Settings& set = settings;
  if (detail::is_solved(mt, set, false)) return stop(st, Status::kSolved, describe("solved", mt));
  if (detail::is_primal_infeasible(mt, set, false)) {
    return stop(st, Status::kPrimalInfeasible, describe_certificate("primal infeasible", mt.pinf));
  }
  if (detail::is_dual_infeasible(mt, set, false)) {
    return stop(st, Status::kDualInfeasible, describe_certificate("dual infeasible", mt.dinf));
  }
  if (st.k >= set.max_iter) {
    return stop(st, Status::kMaxIterations, "reached max_iter = " + std::to_string(set.max_iter));
  }
  if (elapsed > set.time_limit_s) {
    return stop(st, Status::kMaxTime, "reached time_limit_s = " + std::to_string(set.time_limit_s));
  }
  if (set.should_stop && set.should_stop()) {
    return stop(st, Status::kMaxTime, "stopped by should_stop");
  }
  if (st.small_steps >= 3) {
    return stop(st, Status::kInsufficientProgress,
                "insufficient progress: step length below min_step for 3 iterations");
  }
  if (st.since_best >= kMaxStall && it.kappa <= it.tau) {  // not heading to a certificate
    return stop(
        st, Status::kInsufficientProgress,
        "insufficient progress: no better iterate and no halving of pres, dres, gap or mu in " +
            std::to_string(kMaxStall) + " iterations");
  }
  return false;
}

bool Solver::Impl::predictor_corrector(const Metrics& mt, LoopState& st) {
  if (!scale_cones()) {
    return !stop(st, Status::kNumericalError, "numerical error: iterate left the cone interior");
  }
  const bool factored = factor_kkt(W, st.retries);
  st.total_retries += st.retries;
  if (!factored) {
    return !stop(st, Status::kNumericalError,
                 "numerical error: KKT factorization failed after " + std::to_string(st.retries) +
                     " retries");
  }
  // Constant solve and affine (predictor) direction: d_s = lambda o lambda, d_kappa = tau kappa.
  Eigen::VectorXd ll, corr;
  K.product(W.lambda, W.lambda, ll);
  Dir aff, dir;
  constant_and_affine(ll, aff);
  st.sigma = std::pow(1.0 - step_length(aff, 1.0), 3);
  // Combined (corrector) direction with the Mehrotra second-order term.
  W.scaled_product(K, false, 1.0, aff.s, aff.z, corr);
  Eigen::VectorXd ds = ll + corr;
  K.add_identity(ds, -st.sigma * mt.mu);
  const double dk = it.tau * it.kappa + aff.tau * aff.kappa - st.sigma * mt.mu;
  direction(1.0 - st.sigma, ds, dk, -1, dir);
  st.alpha = step_length(dir, settings.max_step_fraction);
  correct_centrality(mt, st, dir);
  st.refine = dir.refine;
  st.small_steps = st.alpha < settings.min_step ? st.small_steps + 1 : 0;
  take_step(dir, st.alpha);
  return true;
}

void Solver::Impl::finalize(const Problem& problem, LoopState& st, Result& res) {
  const bool converged = st.status == Status::kSolved || st.status == Status::kPrimalInfeasible ||
                         st.status == Status::kDualInfeasible;
  Metrics fm = st.best_m;
  if (converged) {
    fm = detail::compute_metrics(sp, K, it, r);
  } else if (std::isfinite(st.best_merit)) {
    it = st.best;
    res.best_iterate_returned = true;
    if (detail::is_solved(st.best_m, settings, true)) {
      st.message = std::string(to_string(st.status)) +
                   "; best iterate meets reduced tolerances: " + describe("almost solved", fm);
      st.status = Status::kAlmostSolved;
    }
  } else {  // never had a usable iterate: return zeros, not NaN
    const auto n = problem.num_variables();
    it = Iterate{Eigen::VectorXd::Zero(n),
                 Eigen::VectorXd::Zero(problem.A.rows()),
                 Eigen::VectorXd::Zero(K.rows()),
                 Eigen::VectorXd::Zero(K.rows()),
                 1.0,
                 1.0};
    fm = Metrics{};
  }
  detail::write_solution(sp, it, st.status, res);
  res.status = st.status;
  res.pcost = fm.pcost;
  res.dcost = fm.dcost;
  res.gap = fm.gap;
  res.pres = fm.pres;
  res.dres = fm.dres;
  res.iterations = st.k;
  res.message = st.message;
  res.factor_retries = st.total_retries;
}

::bdflat::Status Solver::set_warm_start(const Result& previous, double w) {
  if (!(w > 0.0 && w < 1.0)) {
    return make_error(ErrorCode::kInvalidArgument, "set_warm_start: w must be in (0, 1)");
  }
  impl_->warm = Iterate{previous.x, previous.y, previous.z, previous.s, 1.0, 0.0};
  impl_->warm_weight = w;
  return ::bdflat::ok();
}

Expected<Result> Solver::solve(const Problem& problem) {
  Impl& S = *impl_;
  if (auto v = S.settings.validate(); !v) return v.error();
  if (auto v = problem.validate(); !v) return v.error();
  if (!problem.P.isCompressed() || !problem.A.isCompressed() || !problem.G.isCompressed()) {
    Problem compressed = problem;  // the KKT maps index the compressed value arrays
    compressed.P.makeCompressed();
    compressed.A.makeCompressed();
    compressed.G.makeCompressed();
    return solve(compressed);
  }
  kernels::Timer total;
  kernels::ScopedNumThreads threads(S.settings.num_threads);
  Result res;
  S.timings = &res.timings;
  if (auto v = S.prepare(problem); !v) return v.error();
  res.timings.total_analyses = S.total_analyses;
  res.num_dense_columns = S.kkt.num_dense_columns();
  res.kkt_method = S.kkt.method();
  res.num_unreduced_rows = S.kkt.num_unreduced_rows();
  res.factor_nonzeros = S.kkt.factor_nonzeros();
  if (S.settings.verbosity > 0) print_header(problem, S.K.num_soc(), res);
  LoopState st;
  const bool started = S.initialize();
  if (!started) {
    stop(st, Status::kNumericalError,
         "numerical error: the initial KKT system could not be factored");
  }
  for (; started; ++st.k) {
    detail::compute_residuals(S.sp, S.kkt.g_rows(), S.it, S.r);
    const Metrics mt = detail::compute_metrics(S.sp, S.K, S.it, S.r);
    res.history.push_back({st.k, mt.pcost, mt.dcost, mt.gap, mt.pres, mt.dres, mt.mu, st.sigma,
                           st.alpha, S.it.tau, S.it.kappa, st.refine, st.retries});
    if (S.settings.verbosity > 0) print_iteration(res.history.back());
    if (!finite(S.it) || !std::isfinite(mt.mu)) {
      stop(st, Status::kNumericalError, "numerical error: non-finite iterate");
      break;
    }
    if (mt.merit() < st.best_merit) {
      st.best_merit = mt.merit();
      st.best = S.it;
      st.best_m = mt;
      st.since_best = 0;
      made_progress(mt, st.progress_ref);
    } else if (made_progress(mt, st.progress_ref)) {
      st.since_best = 0;
    } else {
      ++st.since_best;
    }
    if (S.check_termination(mt, total.seconds(), st)) break;
    if (!S.predictor_corrector(mt, st)) break;
  }
  S.finalize(problem, st, res);
  res.timings.total_s = total.seconds();
  if (S.settings.verbosity > 0) {
    std::printf("ipm: %s (%.3f s)\n", res.message.c_str(), res.timings.total_s);
  }
  return res;
}

}  // namespace bdflat::ipm
