// Ruiz equilibration of the data [Ruiz 2001; as in Clarabel/OSQP]: diagonal scalings
//   P~ = c D P D, q~ = c D q, G~ = E G D, h~ = E h, A~ = F A D, b~ = F b,
// with E constant on each SOC block (so the cone is preserved). The solution maps back as
//   x = D x~, s = E^{-1} s~, z = E z~ / c, y = F y~ / c.
#pragma once

#include <Eigen/Core>

#include "ipm/cones.h"
#include "ipm/problem.h"

namespace bdflat::ipm {

struct Equilibration {
  Eigen::VectorXd D;  // n, column scaling
  Eigen::VectorXd E;  // m, row scaling of G (uniform within each SOC)
  Eigen::VectorXd F;  // p, row scaling of A
  double c = 1.0;     // objective scaling
};

// Writes the scaled copy of `in` to `out` (same pattern) and returns the scalings.
// passes = 0 gives identity scalings (c = 1). Factors are clipped to [lo, hi] per pass.
Equilibration equilibrate(
    const Problem& in, const ConeSet& K, int passes, double lo, double hi, Problem& out);

}  // namespace bdflat::ipm
