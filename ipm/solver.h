// ipm::Solver: primal-dual interior-point method for
//   min 1/2 x'Px + q'x  s.t.  Gx + s = h, s in K (R+^l x Q^n1 x ...), Ax = b
// on the homogeneous embedding with quadratic objective (tau, kappa; Goulart & Chen 2024,
// reducing to the CVXOPT/ECOS conelp embedding when P = 0), NT scaling, Mehrotra
// predictor-corrector. The KKT system is reduced to SPD normal equations factored by
// CHOLMOD, or (Settings::kkt_method = kQuasidefiniteMumps) the orthant rows stay unreduced
// in a quasidefinite matrix factored by MUMPS LDL'; per iteration one factorization, the
// dense-border solve, one 2-column solve (constant + affine) and one combined solve, each
// with iterative refinement. The symbolic analysis is kept and reused by the next solve() of a
// problem with the same pattern (Problem::same_pattern). Dense columns of G (e.g. a shared epigraph
// t) and the rows of A are eliminated through a dense k x k Schur complement (k = dense columns +
// rows of A): equality constraints are meant to be few (<= ~100s). Thread count:
// settings.num_threads for our parallel loops (kernels/thread_pool.h: workers sleep between
// regions, no environment variable needed); OpenBLAS is kept on one thread meanwhile.
#pragma once

#include <memory>

#include "ipm/problem.h"
#include "ipm/result.h"
#include "ipm/settings.h"
#include "kernels/expected.h"

namespace bdflat::ipm {

class Solver {
 public:
  explicit Solver(Settings settings = {});
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  // Solves `problem`. Errors (Expected) only for invalid settings/problem or a failed
  // setup (e.g. CHOLMOD out of memory during analysis); solver outcomes, including
  // infeasibility and numerical trouble, are in Result::status.
  // The analysis is reused when problem.same_pattern(previous problem).
  Expected<Result> solve(const Problem& problem);

  // Takes the stopping rules of `s` (tol_*, reduced_tol_*, max_iter, time_limit_s, min_step,
  // verbosity) for later solve() calls and keeps everything else, so the symbolic analysis is
  // reused (an SCP loop tightening its subproblem tolerance). Error if `s` is invalid.
  [[nodiscard]] ::bdflat::Status set_stopping_rules(const Settings& s);

  [[nodiscard]] const Settings& settings() const noexcept;
  // A warm start for the next solve() that reaches its first iterate (one that fails its
  // validation keeps it for the one after): its initial point becomes
  //   w·(x, s, y, z, τ = 1, κ = 0) + (1 − w)·(the cold start point, τ = κ = 1),
  // (Skajaa, Andersen & Ye 2013, for the homogeneous embedding) with (x, s, y, z) in the
  // problem's own units (a previous Result of a problem with the same shape). The cold point
  // is interior and (s, z) in the closed cones, so the blend is interior for w < 1; if it
  // is not (s or z outside their cones), the cold point is used. Error if w is not in
  // (0, 1); the sizes are checked against the next problem (ignored if they differ).
  [[nodiscard]] ::bdflat::Status set_warm_start(const Result& previous, double w);
  // Symbolic analyses done so far by this object (for reuse checks).
  [[nodiscard]] int32_t num_analyses() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bdflat::ipm
