// ipm::Result: solution, status, per-iteration history and per-phase timings of one
// solve. Invariant: x, s, z, y are always finite (the best iterate is returned when
// the method stops without converging); for infeasible problems they hold the
// certificate (see ipm::Status), normalized as described there.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "ipm/settings.h"
#include "ipm/status.h"

namespace bdflat::ipm {

struct IterationInfo {
  int32_t iter = 0;
  double pcost = 0;            // (1/2 x'Px + q'x) / tau, unscaled data
  double dcost = 0;            // (-1/2 x'Px - b'y - h'z) / tau
  double gap = 0;              // |pcost - dcost|
  double pres = 0;             // relative primal residual (see Result::pres)
  double dres = 0;             // relative dual residual
  double mu = 0;               // (s'z + tau kappa) / (nu + 1)
  double sigma = 0;            // centering parameter of the step taken, (1 - alpha_aff)^3
  double alpha = 0;            // step length taken (0 before the first step)
  double tau = 0;              // homogeneous embedding tau
  double kappa = 0;            // homogeneous embedding kappa
  int32_t refine_steps = 0;    // iterative refinement steps of the combined solve
  int32_t factor_retries = 0;  // refactorizations with a larger shift in this iteration
};

struct Timings {
  double setup_s = 0;          // validation, equilibration, pattern + scatter maps
  double analyze_s = 0;        // CHOLMOD symbolic analysis (0 when reused)
  double assembly_s = 0;       // KKT value refill (NT blocks -> CSC values)
  double factor_s = 0;         // numeric factorizations incl. dense-column Schur complement
  double solve_s = 0;          // triangular solves incl. iterative refinement
  double cones_s = 0;          // NT scaling, step lengths, cone products
  double total_s = 0;          // wall time of Solver::solve
  int32_t analyses = 0;        // symbolic analyses done by this solve (0 = reused)
  int32_t factorizations = 0;  // numeric factorizations (incl. retries)
  int64_t sparse_solves = 0;   // right-hand sides solved with the sparse factor (all phases)
  int32_t total_analyses = 0;  // analyses done by this Solver object so far
};

struct Result {
  Status status = Status::kNumericalError;
  Eigen::VectorXd x, s, z, y;  // primal x, slack s, duals z (cone rows) and y (equalities)
  double pcost = 0;            // 1/2 x'Px + q'x
  double dcost = 0;            // -1/2 x'Px - b'y - h'z
  double gap = 0;              // |pcost - dcost|
  double pres = 0;             // max(||Gx+s-h||, ||Ax-b||)_inf / max(1, ||h||+||x||+||s||, ...)
  double dres = 0;             // ||Px+q+G'z+A'y||_inf / max(1, ||q|| + ||x|| + ||z||)
  int32_t iterations = 0;
  int32_t num_dense_columns = 0;                     // columns of G handled by the bordered solve
  KktMethod kkt_method = KktMethod::kNormalCholmod;  // the KKT method used (kAuto resolved)
  int32_t num_unreduced_rows = 0;  // orthant rows kept unreduced (kQuasidefiniteMumps)
  double factor_nonzeros = 0;      // nnz(L) of the sparse factor
  // Fallbacks this solve used: refactorizations with a raised regularization shift (all
  // iterations), and whether x, s, z, y are the best iterate rather than the last one.
  int32_t factor_retries = 0;
  bool best_iterate_returned = false;
  std::vector<IterationInfo> history;
  Timings timings;
  std::string message;  // the stopping predicate with its numbers
};

}  // namespace bdflat::ipm
