// Element-wise vector updates of the IPM loop (take_step, directions, refinement) over
// fixed blocks in parallel (kernels::parallel_blocks): the per-element arithmetic is that
// of the serial Eigen expression, so results do not depend on the thread count.
#pragma once

#include <Eigen/Core>

#include "kernels/parallel_for.h"

namespace bdflat::ipm {

// y += a x.
inline void add_scaled(double a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  kernels::parallel_blocks(y.size(), [&](int64_t lo, int64_t hi) {
    y.segment(lo, hi - lo) += a * x.segment(lo, hi - lo);
  });
}

// out = u + a v.
inline void sum_scaled(const Eigen::VectorXd& u,
                       double a,
                       const Eigen::VectorXd& v,
                       Eigen::VectorXd& out) {
  out.resize(u.size());
  kernels::parallel_blocks(u.size(), [&](int64_t lo, int64_t hi) {
    out.segment(lo, hi - lo) = u.segment(lo, hi - lo) + a * v.segment(lo, hi - lo);
  });
}

}  // namespace bdflat::ipm
