// Vector operations of the IPM loop in parallel over fixed blocks (kernels::parallel_blocks,
// parallel_sum): element-wise updates (take_step, directions, refinement) with the
// per-element arithmetic of the serial Eigen expression, max-norms (exact, NaN propagated) and
// dot products (fixed order), so results do not depend on the thread count.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <vector>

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

// max_i |v_i| of a vector expression (0 when empty; NaN if any entry is NaN), over fixed
// blocks in parallel: exactly the serial maximum.
template <class E>
double inf_norm(const Eigen::MatrixBase<E>& v) {
  const int64_t n = v.size();
  if (n == 0) return 0.0;
  const int64_t blocks = (n + kernels::kVectorChunk - 1) / kernels::kVectorChunk;
  std::vector<double> part(static_cast<size_t>(blocks));
  kernels::parallel_blocks(n, [&](int64_t lo, int64_t hi) {
    part[static_cast<size_t>(lo / kernels::kVectorChunk)] =
        v.segment(lo, hi - lo).cwiseAbs().template maxCoeff<Eigen::PropagateNaN>();
  });
  double m = 0.0;
  for (double p : part) {
    if (std::isnan(p)) return std::numeric_limits<double>::quiet_NaN();
    m = std::max(m, p);
  }
  return m;
}

// a'b of vector expressions in kernels::parallel_sum's fixed order (the same at any thread
// count).
template <class A, class B>
double dot(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return kernels::parallel_sum(a.size(), [&](int64_t i) { return a.coeff(i) * b.coeff(i); });
}

}  // namespace bdflat::ipm
