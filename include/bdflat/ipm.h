// bdflat's SOCP solver alone (target bdflat::ipm, no mesh code):
//   minimize ½xᵀPx + qᵀx  s.t.  Gx + s = h, s ∈ R₊^l × Q^{n1} × …,  Ax = b
// on Eigen::SparseMatrix<double> (CSC) data, cones as orthant size + SOC sizes
// (ipm::Problem, ipm::ConeDims), with its Settings, Result (status, x, s, z, y,
// objectives, residuals, iterations, timings) and CBF read / write. These are the types the
// parametrizer itself uses (installed from ipm/ as they are).
#pragma once

#include "ipm/cbf.h"
#include "ipm/problem.h"
#include "ipm/result.h"
#include "ipm/settings.h"
#include "ipm/solver.h"
#include "ipm/status.h"
#include "kernels/expected.h"

namespace bdflat::ipm {

// One solve with a fresh Solver (use Solver directly to reuse the symbolic analysis across
// problems of one pattern). Error only for invalid settings / problem or a failed setup;
// solver outcomes (infeasible, max_iter, ...) are Result::status.
[[nodiscard]] inline Expected<Result> solve(const Problem& problem,
                                            const Settings& settings = Settings()) {
  Solver solver(settings);
  return solver.solve(problem);
}

}  // namespace bdflat::ipm
