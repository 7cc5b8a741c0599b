// ipm::Settings: every knob of the interior-point solver, with defaults (Clarabel/ECOS
// values, see docs/design.md §5.1). validate() names the first bad field.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string_view>

#include "kernels/expected.h"
#include "kernels/spd_factorization.h"

namespace bdflat::ipm {

// How the KKT system of each iteration is factored (see kkt_system.h).
enum class KktMethod {
  kAuto,           // quasidefinite (ours) when there are row groups and >= quasidefinite_min_size
                   // sparse variables, else normal equations (kkt_quasidefinite.cpp)
  kNormalCholmod,  // every block reduced into H = P + G'W^{-2}G, CHOLMOD supernodal LL'
  kQuasidefiniteMumps,       // long orthant rows grouped by multiple sparse parts, one unreduced
                             // row per group in a quasidefinite matrix, MUMPS LDL'
  kQuasidefiniteSupernodal,  // the same quasidefinite matrix, our supernodal LDL'
                             // (kernels/supernodal_ldl.h, tree-parallel)
};
const char* to_string(KktMethod m) noexcept;
// "auto", "cholmod", "mumps", "ldl" (the to_string names are accepted too).
[[nodiscard]] ::bdflat::Expected<KktMethod> parse_kkt_method(std::string_view name);

// How the initial s and z are moved into the cone interior (after the two least-squares
// solves of Solver::Impl::initialize()).
enum class StartPoint {
  kBalanced,   // Mehrotra's heuristic [Mehrotra 1992 §7] with the cone identity e: shift by
               // 1.5 x the infeasibility, then by 0.5 s'z / e'z (s) and 0.5 s'z / e's (z)
  kUnitShift,  // ECOS / CVXOPT: shift by 1 + the infeasibility when not interior
};
const char* to_string(StartPoint p) noexcept;

struct Settings {
  // --- termination (full accuracy) ---
  double tol_gap_abs = 1e-8;     // |pcost - dcost| <= tol_gap_abs, or
  double tol_gap_rel = 1e-8;     // |pcost - dcost| <= tol_gap_rel * max(1, min(|pcost|,|dcost|))
  double tol_feas = 1e-8;        // primal/dual residuals relative to max(1, data + iterate norms)
  double tol_infeas_abs = 1e-8;  // certificate residual bound (absolute)
  double tol_infeas_rel = 1e-8;  // certificate residual bound relative to |h'z + b'y| or |q'x|
  double tol_ktratio = 1e-6;     // kappa/tau below this for an optimality exit
  // --- reduced accuracy (kAlmostSolved when progress stops) ---
  double reduced_tol_gap_abs = 5e-5;     // as tol_gap_abs
  double reduced_tol_gap_rel = 5e-5;     // as tol_gap_rel
  double reduced_tol_feas = 1e-4;        // as tol_feas
  double reduced_tol_infeas_abs = 5e-5;  // as tol_infeas_abs
  double reduced_tol_infeas_rel = 5e-5;  // as tol_infeas_rel
  double reduced_tol_ktratio = 1e-4;     // as tol_ktratio
  // --- iteration control ---
  StartPoint start_point = StartPoint::kBalanced;  // measured: 409 -> 352 IPM iterations
                                                   // over 10 synthetic / SCP problems
  int32_t max_iter = 100;                          // IPM iteration cap
  double time_limit_s = std::numeric_limits<double>::infinity();  // wall-clock cap (s)
  // Asked once per iteration where time_limit_s is checked; true ends the solve as kMaxTime
  // with the message "stopped by should_stop" (a library caller's cancel, e.g. Ctrl-C).
  std::function<bool()> should_stop;
  double max_step_fraction = 0.99;  // step = fraction * step to the cone boundary
  double min_step = 1e-8;           // alpha below this for 3 iterations -> insufficient progress
  // Centrality correctors after the Mehrotra step [Gondzio 1996, for SOCs through the Jordan
  // spectrum]: the complementarity products at a longer trial step are pulled into
  // [beta_min, beta_max] * sigma mu and the correction is kept if it lengthens the step.
  // V1 synthetic (1e-8): 36 -> 30 IPM iterations at 10K and 35 -> 30 at 100K with 1.
  int32_t max_correctors = 1;  // correctors per iteration (0 = plain Mehrotra)
  // trial step = min(1, alpha + this). 0.6, not 0.3: 100K synthetic 28 -> 26 IPM iterations,
  // 27 SCP / synthetic dumps 704 -> 684 (0.5: 688, 0.7: 688 but 100K 24, 0.75: 100K 30).
  double corrector_step_increase = 0.6;
  double corrector_beta_min = 0.1;   // lower end of the target band (times sigma mu)
  double corrector_beta_max = 10.0;  // upper end (a correction is at least -beta_max sigma mu)
  double corrector_min_gain = 1.01;  // kept only if the step grows by this factor
  int32_t verbosity = 0;             // 0 silent, 1 one line per iteration to stdout
  int32_t num_threads = 0;           // threads of our parallel loops; 0 = all CPUs
  // --- KKT linear algebra ---
  double static_reg = 1e-10;  // delta = static_reg + static_reg_proportional * max diag(H);
                              // 1e-8 needed ~25% more refinement solves (V1 synthetic, SCP dumps)
  double static_reg_proportional =
      1e-16;  //   added to the x diagonal (and -static_reg on the y diagonal)
  double dynamic_shift_initial =
      1e-13;  // first extra shift after kNotPositiveDefinite, times max(1, max diag(H))
  double dynamic_shift_growth = 100.0;  // beta *= growth on each further failure
  int32_t max_factor_retries = 6;       // refactorizations with larger shift before kNumericalError
  int32_t refine_max_iter = 10;         // iterative refinement steps on the unreduced KKT residual
  bool refine_affine = true;     // refine the predictor direction too (false saves ~1 solve per
                                 //   iteration; one seeded random test then ends kAlmostSolved)
  double refine_reltol = 1e-10;  // stop when ||res|| <= reltol * ||rhs|| (+ abstol); 1e-13
                                 //   cost 30% more solves for the same iterates (V1, 10K-30K)
  double refine_abstol = 1e-10;  // absolute part of the refinement stopping test
  // Both are raised to refine_tol_factor x min(tol_gap_rel, tol_feas) when that is larger: a
  // solve to 1e-4 (an early SCP subproblem) needs its directions to ~1e-8, not 1e-10. Measured
  // (bench/RESULTS.md, "Session 20"): horse.ply's 100K subproblems at 1e-4, sparse solves
  // 234 -> 179 and 365 -> 265 at the same IPM iterations; its whole run (2 threads) 85.7-89.3 s
  // -> 71.9-72.4 s, SCP iterations median 5.7-6.0 -> 5.0 s, same 13 iterations and max √τ; the
  // 44 shared models (V1) within -1.9%..+0.7% of max √τ. 0: the fixed tolerances above. Solves
  // at the default 1e-8 are unchanged.
  double refine_tol_factor = 1e-4;
  double refine_stop_ratio = 5.0;           // stop when the residual falls by less than this factor
  KktMethod kkt_method = KktMethod::kAuto;  // KKT factorization (kAuto: kkt_quasidefinite.cpp)
  int32_t unreduced_row_min_nnz = 4;        // quasidefinite: orthant rows with >= this many
                                            // sparse entries stay unreduced (grouped)
  int32_t quasidefinite_min_size = 5000;    // kAuto: quasidefinite from this many sparse variables
                                            // (below it the normal path: on the SCP test
                                            // disk's V5 the quasidefinite IPM stalls)
  kernels::Ordering ordering = kernels::Ordering::kMetis;  // CHOLMOD fill-reducing ordering
  bool dense_columns = true;          // keep dense columns out of the factor (bordered solve)
  int32_t dense_column_min_nnz = 40;  // a column of G is dense if nnz > max(this,
  double dense_column_factor = 10.0;  //   factor * nnz(G)/n)
  int32_t max_dense_columns = 32;     // at most this many columns are treated as dense
  // The dense columns and every equality row form a dense border of the KKT factor
  // (kkt_system.h): about 8·(3·n·k + 3·k²) bytes for k = dense columns + rows of A. setup()
  // refuses a problem whose border needs more than this many MiB with a clear error instead
  // of failing inside an allocation (an SCP subproblem with one curvature equality per vertex,
  // variants::BuilderSettings::hard_curvature: 63 GiB at 106K faces, 53K rows of A).
  // The same limit holds for each cone's dense block (kkt_setup.cpp, build_blocks): a cone
  // of d rows over c variables needs about 8·(d·c + 1.5·c²) bytes (a QR cone over the
  // 145K edges of a 100K-face mesh: 400 GiB).
  double max_dense_border_mib = 4096;
  // --- data scaling ---
  // Ruiz passes on [P A' G'; A; G] (0 = off). Off by default: measured on SCP subproblem
  // dumps at 1e-8, 10 passes (with the cost scaling c clipped to [1e-4, 1e4]) cost IPM
  // iterations on every one: face V2 step 2 100 (not converged) -> 27, pegaso V1 step 8
  // 43 -> 23, block 25 -> 12, hemisphere 28 -> 19, sculpt 22 -> 20; 100K synthetic 30 -> 27.
  int32_t equilibrate_passes = 0;
  double equilibrate_min = 1e-4;  // clip of each scaling factor from below
  double equilibrate_max = 1e4;   // clip of each scaling factor from above

  [[nodiscard]] ::bdflat::Status validate() const;
};

}  // namespace bdflat::ipm
