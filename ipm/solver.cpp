// ipm::Solver: the predictor-corrector loop on the homogeneous embedding; see solver.h.
// Newton system for a right-hand side d = (d_x, d_y, d_z, d_tau, d_s, d_kappa):
//   K [x2; y2; z2] = [-d_x; -d_y; -d_z + W (lambda \ d_s)],  K [x1; y1; z1] = [-q; b; h],
//   dtau = (-d_tau + d_kappa/tau - (q + 2Px/tau)'x2 - b'y2 - h'z2)
//          / ((q + 2Px/tau)'x1 + b'y1 + h'z1 - x'Px/tau^2 - kappa/tau)
//   (the denominator equals -(||x1 - x/tau||_P^2 + ||W z1||^2 + kappa/tau) < 0 for exact solves),
//   (dx, dy, dz) = v2 + dtau v1,  ds = -W (lambda \ d_s + W dz),  dkappa = -(d_kappa + kappa
//   dtau)/tau.
// Affine: d = (r, lambda o lambda, tau kappa); combined: d = ((1 - sigma) r,
//   lambda o lambda + (W^{-1} ds_a) o (W dz_a) - sigma mu e, tau kappa + dtau_a dkappa_a - sigma
//   mu),
// sigma = (1 - alpha_aff)^3 [Mehrotra; ECOS; Clarabel].
#include "ipm/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ipm/solver_impl.h"
#include "ipm/vector_ops.h"
#include "kernels/parallel_for.h"
#include "kernels/timer.h"

namespace bdflat::ipm {

::bdflat::Status Solver::Impl::prepare(const Problem& p) {
  kernels::Timer timer;
  const bool reuse = pattern.has_value() && p.same_pattern(*pattern);
  if (!reuse) K = ConeSet(p.cones);
  sp.eq = equilibrate(p, K, settings.equilibrate_passes, settings.equilibrate_min,
                      settings.equilibrate_max, sp.data);
  const SparseMatrix Pt = sp.data.P.transpose();
  sp.Pfull = sp.data.P + Pt;
  for (Eigen::Index j = 0; j < sp.Pfull.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator e(sp.Pfull, j); e; ++e) {
      if (e.row() == j) e.valueRef() *= 0.5;
    }
  }
  auto nrm = [](const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; };
  sp.norm_q = nrm(p.q);
  sp.norm_h = nrm(p.h);
  sp.norm_b = nrm(p.b);
  // Set up (pattern analysis) on the equilibrated data: the quasidefinite row grouping
  // depends on values; a reused setup whose grouping the new values break is redone.
  bool analyzed = false;
  if (!reuse || !kkt.load_values(sp.data)) {
    if (auto st = kkt.setup(sp.data, K, settings, *timings); !st) return st;
    total_analyses += timings->analyses;
    pattern = p;
    analyzed = true;
    if (!kkt.load_values(sp.data)) {
      return make_error(ErrorCode::kInternal, "KKT row grouping does not hold for its own data");
    }
  }
  // The stopping rules may have changed since the setup (set_stopping_rules).
  const double loose =
      settings.refine_tol_factor * std::min(settings.tol_gap_rel, settings.tol_feas);
  kkt.set_refine_tolerance(std::max(settings.refine_reltol, loose),
                           std::max(settings.refine_abstol, loose));
  timings->setup_s += timer.seconds() - (analyzed ? timings->analyze_s : 0.0);
  return ::bdflat::ok();
}

bool Solver::Impl::factor_kkt(const NtScaling& scaling, int32_t& retries) {
  return kkt.factor(scaling, *timings, retries) == kernels::FactorStatus::kOk;
}

// Moves s and z (least-squares points) into int K by Settings::start_point. kBalanced
// [Mehrotra 1992 §7, for cones with min eigenvalue margins and e'v = Σ orthant v + Σ SOC v_0]:
// s^ = s + max(1.5 a_s, 0) e (a = -margin), likewise z^, then s0 = s^ + ½ (s^'z^)/(e'z^) e and
// z0 = z^ + ½ (s^'z^)/(e's^) e, so s0 and z0 are of the size their products need instead of
// 1 per cone (V4 SCP subproblems: 84 -> 61 IPM iterations). Degenerate products (s^'z^ <= 0,
// e.g. s = z = 0): the unit shift.
void Solver::Impl::shift_into_cones() {
  const int32_t m = K.rows();
  auto unit_shift = [&](Eigen::VectorXd& v) {
    const double a = -K.min_margin(v);
    if (m > 0 && a >= 0.0) K.add_identity(v, 1.0 + a);
  };
  if (settings.start_point == StartPoint::kBalanced && m > 0) {
    Eigen::VectorXd s = it.s, z = it.z, e = Eigen::VectorXd::Zero(m);
    for (Eigen::VectorXd* v : {&s, &z}) {
      const double a = -K.min_margin(*v);
      if (a > 0.0) K.add_identity(*v, 1.5 * a);
    }
    K.add_identity(e, 1.0);
    const double sz = s.dot(z), ds = 0.5 * sz / e.dot(z), dz = 0.5 * sz / e.dot(s);
    if (std::isfinite(ds) && std::isfinite(dz) && ds > 0.0 && dz > 0.0) {
      K.add_identity(s, ds);
      K.add_identity(z, dz);
      if (K.min_margin(s) > 0.0 && K.min_margin(z) > 0.0) {
        it.s = std::move(s);
        it.z = std::move(z);
        return;
      }
    }
  }
  unit_shift(it.s);
  unit_shift(it.z);
}

// ECOS/CVXOPT initialization with W = I: x, s from K [x; y; -s] = [0; b; h],
// y, z from K [x; y; z] = [-q; 0; 0], both shifted into int K (shift_into_cones()).
bool Solver::Impl::initialize() {
  const int32_t n = sp.data.num_variables(), m = K.rows();
  const auto p = static_cast<int32_t>(sp.data.A.rows());
  Eigen::VectorXd e = Eigen::VectorXd::Zero(m);
  K.add_identity(e, 1.0);
  if (!W.compute(K, e, e)) return false;
  int32_t retries = 0;
  if (!factor_kkt(W, retries)) return false;
  // Both systems in one batched solve (one pass through the factor per refinement round).
  std::vector<KktVectors> sol;
  kkt.solve_many({KktVectors{Eigen::VectorXd::Zero(n), sp.data.b, sp.data.h},
                  KktVectors{-sp.data.q, Eigen::VectorXd::Zero(p), Eigen::VectorXd::Zero(m)}},
                 sol, {-1, -1}, *timings);
  it.x = std::move(sol[0].x);
  it.s = -sol[0].z;
  it.y = std::move(sol[1].y);
  it.z = std::move(sol[1].z);
  shift_into_cones();
  it.tau = 1.0;
  it.kappa = 1.0;
  if (warm) blend_warm_start();
  return it.x.allFinite() && it.s.allFinite() && it.z.allFinite() && it.y.allFinite();
}

// Solver::set_warm_start: the previous point in the equilibrated units (x~ = x/D, s~ = E s,
// z~ = c z/E, y~ = c y/F at τ = 1), blended with the cold start it; kept cold if the blend
// leaves the cones or the sizes differ. Used once.
void Solver::Impl::blend_warm_start() {
  const Iterate w = std::move(*warm);
  warm.reset();
  const Equilibration& eq = sp.eq;
  if (w.x.size() != it.x.size() || w.s.size() != it.s.size() || w.z.size() != it.z.size() ||
      w.y.size() != it.y.size()) {
    return;
  }
  const double a = warm_weight, b = 1.0 - warm_weight;
  Iterate n = it;
  n.x = a * w.x.cwiseQuotient(eq.D) + b * it.x;
  n.s = a * w.s.cwiseProduct(eq.E) + b * it.s;
  n.z = a * eq.c * w.z.cwiseQuotient(eq.E) + b * it.z;
  n.y = a * eq.c * w.y.cwiseQuotient(eq.F) + b * it.y;
  n.tau = 1.0;
  n.kappa = b * it.kappa;
  if (K.rows() > 0 && (K.min_margin(n.s) <= 0.0 || K.min_margin(n.z) <= 0.0)) return;
  if (!n.x.allFinite() || !n.s.allFinite() || !n.z.allFinite() || !n.y.allFinite()) return;
  it = std::move(n);
}

bool Solver::Impl::scale_cones() {
  kernels::ScopedTimer st(&timings->cones_s);
  return W.compute(K, it.s, it.z);
}

void Solver::Impl::finish_constant(KktVectors& v1) {
  x1 = std::move(v1.x);
  y1 = std::move(v1.y);
  z1 = std::move(v1.z);
  const Eigen::VectorXd dxt = x1 - it.x / it.tau;
  Eigen::VectorXd wz;
  W.apply_w(K, z1, wz);
  const double stable = -(dxt.dot(sp.Pfull * dxt) + dot(wz, wz) + it.kappa / it.tau);
  // The direct form keeps the linearized tau row exact even when the K solves carry
  // small errors (the stable form above assumes exact solves); it equals `stable` in
  // exact arithmetic and is used unless rounding made it non-negative.
  const double tau = it.tau;
  const double direct = dot(sp.data.q + 2.0 / tau * r.Px, x1) + sp.data.b.dot(y1) +
                        dot(sp.data.h, z1) - r.xPx / (tau * tau) - it.kappa / tau;
  den = direct < 0.0 ? direct : stable;
}

void Solver::Impl::direction_rhs(double one_minus_sigma,
                                 const Eigen::VectorXd& ds_rhs,
                                 Eigen::VectorXd& t,
                                 KktVectors& rhs) {
  Eigen::VectorXd wt;
  {
    kernels::ScopedTimer st(&timings->cones_s);
    K.inverse_product(W.lambda, ds_rhs, t);
    W.apply_w(K, t, wt);
  }
  const double g = one_minus_sigma;
  rhs.x = -g * r.rx;
  rhs.y = -g * r.ry;
  rhs.z = -g * r.rz + wt;
}

void Solver::Impl::direction_finish(double one_minus_sigma,
                                    const Eigen::VectorXd& t,
                                    double dkappa_rhs,
                                    const KktVectors& v2,
                                    Dir& d) {
  const double g = one_minus_sigma;
  const double tau = it.tau;
  const double num = -g * r.rtau + dkappa_rhs / tau - dot(sp.data.q + 2.0 / tau * r.Px, v2.x) -
                     sp.data.b.dot(v2.y) - dot(sp.data.h, v2.z);
  d.tau = num / den;
  sum_scaled(v2.x, d.tau, x1, d.x);
  d.y = v2.y + d.tau * y1;
  sum_scaled(v2.z, d.tau, z1, d.z);
  d.kappa = -(dkappa_rhs + it.kappa * d.tau) / tau;
  kernels::ScopedTimer st(&timings->cones_s);
  W.apply_ds(K, d.z, t, d.s);
}

// The constant system K v1 = [-q; b; h] and the affine system share one batched solve
// (one pass through the factor per refinement round instead of two).
void Solver::Impl::constant_and_affine(const Eigen::VectorXd& ll, Dir& aff) {
  std::vector<KktVectors> rhs(2), sol;
  rhs[0] = KktVectors{-sp.data.q, sp.data.b, sp.data.h};
  Eigen::VectorXd t;
  direction_rhs(1.0, ll, t, rhs[1]);
  const std::vector<int32_t> steps =
      kkt.solve_many(rhs, sol, {-1, settings.refine_affine ? -1 : 0}, *timings);
  finish_constant(sol[0]);
  aff.refine = steps[1];
  direction_finish(1.0, t, it.tau * it.kappa, sol[1], aff);
}

void Solver::Impl::direction(double one_minus_sigma,
                             const Eigen::VectorXd& ds_rhs,
                             double dkappa_rhs,
                             int32_t max_refine,
                             Dir& d) {
  Eigen::VectorXd t;
  KktVectors rhs, v2;
  direction_rhs(one_minus_sigma, ds_rhs, t, rhs);
  d.refine = kkt.solve(rhs.x, rhs.y, rhs.z, v2.x, v2.y, v2.z, *timings, max_refine);
  direction_finish(one_minus_sigma, t, dkappa_rhs, v2, d);
}

double Solver::Impl::step_length(const Dir& d, double fraction) const {
  kernels::ScopedTimer st(&timings->cones_s);
  double a = std::numeric_limits<double>::infinity();
  if (d.tau < 0.0) a = std::min(a, -it.tau / d.tau);
  if (d.kappa < 0.0) a = std::min(a, -it.kappa / d.kappa);
  a = K.max_step(it.s, d.s, a);
  a = K.max_step(it.z, d.z, a);
  return std::min(1.0, fraction * a);
}

void Solver::Impl::take_step(const Dir& d, double alpha) {
  add_scaled(alpha, d.x, it.x);
  it.y += alpha * d.y;
  add_scaled(alpha, d.z, it.z);
  add_scaled(alpha, d.s, it.s);
  it.tau += alpha * d.tau;
  it.kappa += alpha * d.kappa;
}

Solver::Solver(Settings settings) : impl_(std::make_unique<Impl>()) { impl_->settings = settings; }
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;
const Settings& Solver::settings() const noexcept { return impl_->settings; }

::bdflat::Status Solver::set_stopping_rules(const Settings& s) {
  if (auto v = s.validate(); !v) return v;
  Settings& t = impl_->settings;
  t.tol_gap_abs = s.tol_gap_abs;
  t.tol_gap_rel = s.tol_gap_rel;
  t.tol_feas = s.tol_feas;
  t.tol_infeas_abs = s.tol_infeas_abs;
  t.tol_infeas_rel = s.tol_infeas_rel;
  t.tol_ktratio = s.tol_ktratio;
  t.reduced_tol_gap_abs = s.reduced_tol_gap_abs;
  t.reduced_tol_gap_rel = s.reduced_tol_gap_rel;
  t.reduced_tol_feas = s.reduced_tol_feas;
  t.reduced_tol_infeas_abs = s.reduced_tol_infeas_abs;
  t.reduced_tol_infeas_rel = s.reduced_tol_infeas_rel;
  t.reduced_tol_ktratio = s.reduced_tol_ktratio;
  t.max_iter = s.max_iter;
  t.time_limit_s = s.time_limit_s;
  t.should_stop = s.should_stop;
  t.min_step = s.min_step;
  t.verbosity = s.verbosity;
  return ::bdflat::ok();
}
int32_t Solver::num_analyses() const noexcept { return impl_->total_analyses; }

}  // namespace bdflat::ipm
