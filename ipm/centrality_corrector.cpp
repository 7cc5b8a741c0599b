// Multiple centrality correctors [Gondzio 1996, "Multiple centrality corrections in a
// primal-dual method for linear programming"], carried to SOCs through the Jordan spectrum.
// In the NT-scaled space (W^{-1} ds, W dz around lambda) the trial point at alpha~ = min(1,
// alpha + increase) has products v = (lambda + a~ W^{-1} ds) o (lambda + a~ W dz) and
// v_tk = (tau + a~ dtau)(kappa + a~ dkappa). Blocks whose spectrum leaves [b_min, b_max] sigma mu
// are moved back (ConeSet::spectral_correction), giving dv; the correction direction solves the
// Newton system with zero residual part and d_s = -dv, d_kappa = -dv_tk (the system is linear,
// so dir + correction is the direction of the combined right-hand side minus dv). It is kept
// when the step grows by corrector_min_gain. Measured, V1 synthetic at 1e-8: 36 -> 30
// iterations at 10K triangles, 35 -> 30 at 100K, one correction solve each, unrefined (the
// refined direction carries the residuals; refining the correction changed no iterate count).
#include <algorithm>

#include "ipm/solver_impl.h"
#include "ipm/vector_ops.h"
#include "kernels/timer.h"

namespace bdflat::ipm {

void Solver::Impl::correct_centrality(const Metrics& mt, LoopState& st, Dir& dir) {
  const Settings& set = settings;
  const double target = st.sigma * mt.mu;
  const double lo = set.corrector_beta_min * target, hi = set.corrector_beta_max * target;
  Eigen::VectorXd v, dv;
  for (int32_t c = 0; c < set.max_correctors; ++c) {
    const double boundary = st.alpha / set.max_step_fraction;  // step to the boundary (<= 1)
    if (boundary >= 1.0) return;
    const double a = std::min(1.0, boundary + set.corrector_step_increase);
    {
      kernels::ScopedTimer t(&timings->cones_s);
      W.scaled_product(K, true, a, dir.s, dir.z, v);
      K.spectral_correction(v, lo, hi, dv);
    }
    const double vtk = (it.tau + a * dir.tau) * (it.kappa + a * dir.kappa);
    Dir next;  // the correction, then dir + correction
    direction(0.0, -dv, -spectral_move(vtk, lo, hi), 0, next);
    add_scaled(1.0, dir.x, next.x);
    next.y += dir.y;
    add_scaled(1.0, dir.z, next.z);
    add_scaled(1.0, dir.s, next.s);
    next.tau += dir.tau;
    next.kappa += dir.kappa;
    next.refine = dir.refine;
    const double alpha = step_length(next, set.max_step_fraction);
    if (!(alpha >= set.corrector_min_gain * st.alpha)) return;
    dir = std::move(next);
    st.alpha = alpha;
  }
}

}  // namespace bdflat::ipm
