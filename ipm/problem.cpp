#include "ipm/problem.h"

#include <cmath>
#include <numeric>
#include <string>

namespace bdflat::ipm {
namespace {

bool all_finite(const Vector& v) { return v.allFinite(); }

bool all_finite(const SparseMatrix& M) {
  for (int32_t k = 0; k < M.nonZeros(); ++k) {
    if (!std::isfinite(M.valuePtr()[k])) return false;
  }
  return true;
}

bool same_structure(const SparseMatrix& a, const SparseMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  if (!a.isCompressed() || !b.isCompressed()) return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

::bdflat::Status fail(const std::string& what) {
  return make_error(ErrorCode::kInvalidArgument, what);
}

}  // namespace

int32_t ConeDims::total_rows() const {
  return nonneg + std::accumulate(soc.begin(), soc.end(), int32_t{0});
}

::bdflat::Status Problem::validate() const {
  const auto n = static_cast<Eigen::Index>(q.size());
  if (P.rows() != n || P.cols() != n) return fail("P must be n x n with n = size(q)");
  if (G.cols() != n) return fail("G must have n = size(q) columns");
  if (A.cols() != n && A.rows() != 0) return fail("A must have n = size(q) columns");
  if (G.rows() != h.size()) return fail("G rows must equal size(h)");
  if (A.rows() != b.size()) return fail("A rows must equal size(b)");
  if (cones.nonneg < 0) return fail("cones.nonneg must be >= 0");
  for (size_t k = 0; k < cones.soc.size(); ++k) {
    if (cones.soc[k] < 2) {
      return fail("second-order cone " + std::to_string(k) + " has dimension " +
                  std::to_string(cones.soc[k]) + " < 2");
    }
  }
  if (cones.total_rows() != G.rows()) {
    return fail("cone dimensions sum to " + std::to_string(cones.total_rows()) + " but G has " +
                std::to_string(G.rows()) + " rows");
  }
  if (!all_finite(q) || !all_finite(h) || !all_finite(b)) return fail("q, h or b is not finite");
  if (!all_finite(P) || !all_finite(A) || !all_finite(G)) return fail("P, A or G is not finite");
  for (int32_t j = 0; j < P.outerSize(); ++j) {
    for (SparseMatrix::InnerIterator it(P, j); it; ++it) {
      if (it.row() > j) return fail("P must hold the upper triangle only");
    }
  }
  return ok();
}

bool Problem::same_pattern(const Problem& other) const {
  return q.size() == other.q.size() && cones.nonneg == other.cones.nonneg &&
         cones.soc == other.cones.soc && same_structure(P, other.P) && same_structure(A, other.A) &&
         same_structure(G, other.G);
}

}  // namespace bdflat::ipm
