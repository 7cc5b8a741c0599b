// Internal to ipm/: the homogeneous-embedding iterate (x, y, z, s, tau, kappa) of the
// scaled problem, its residuals, and the unscaled quality measures used by termination.
//   r_x = P x + A'y + G'z + q tau,   r_y = A x - b tau,   r_z = G x + s - h tau,
//   r_tau = q'x + b'y + h'z + x'Px / tau + kappa       [Goulart & Chen 2024, §3].
#pragma once

#include <Eigen/Core>

#include "ipm/cones.h"
#include "ipm/equilibration.h"
#include "ipm/problem.h"
#include "ipm/result.h"
#include "ipm/settings.h"

namespace bdflat::ipm::detail {

struct Iterate {
  Eigen::VectorXd x, y, z, s;
  double tau = 1.0, kappa = 1.0;
};

struct Residuals {
  Eigen::VectorXd rx, ry, rz, Px;  // Px = P~ x~ (scaled)
  Eigen::VectorXd Gtz;             // G~' z~ (part of rx; reused by the infeasibility test)
  double rtau = 0.0, xPx = 0.0;
};

// Scaled data plus what termination needs from the original data.
struct ScaledProblem {
  Problem data;        // equilibrated copy
  SparseMatrix Pfull;  // symmetric P~ (both triangles)
  Equilibration eq;
  double norm_q = 0, norm_h = 0, norm_b = 0;  // original data, inf-norms
};

// Unscaled measures of an iterate.
struct Metrics {
  double pcost = 0, dcost = 0, gap = 0, gap_rel = 0, pres = 0, dres = 0, mu = 0;
  double pinf = 0, dinf = 0;  // normalized certificate residuals (inf if not applicable)
  bool pinf_sign = false, dinf_sign = false;  // h'z + b'y < 0, q'x < 0
  [[nodiscard]] double merit() const;
};

// g_rows: sp.data.G in row-major order (KktSystem::g_rows()), for the parallel G x product.
void compute_residuals(const ScaledProblem& sp,
                       const RowSparseMatrix& g_rows,
                       const Iterate& it,
                       Residuals& r);
Metrics compute_metrics(const ScaledProblem& sp,
                        const ConeSet& K,
                        const Iterate& it,
                        const Residuals& r);
bool is_solved(const Metrics& mt, const Settings& s, bool reduced);
bool is_primal_infeasible(const Metrics& mt, const Settings& s, bool reduced);
bool is_dual_infeasible(const Metrics& mt, const Settings& s, bool reduced);
// Writes the unscaled solution (or normalized certificate for infeasible statuses).
void write_solution(const ScaledProblem& sp, const Iterate& it, Status status, Result& res);

}  // namespace bdflat::ipm::detail
