// Zero-copy cholmod_sparse view (stype = +1: the upper triangle) of an Eigen CSC matrix, for the
// CHOLMOD calls inside kernels/ (factorization, orderings). CHOLMOD only reads it: the
// const_casts are never written through. Internal header: includes cholmod.h.
#pragma once

#include <cholmod.h>

#include "kernels/spd_factorization.h"

namespace bdflat::kernels::detail {

inline cholmod_sparse cholmod_upper_view(const SparseMatrix& A) {
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(A.rows());
  s.ncol = static_cast<size_t>(A.cols());
  s.nzmax = static_cast<size_t>(A.nonZeros());
  s.p = const_cast<int32_t*>(A.outerIndexPtr());  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  s.i = const_cast<int32_t*>(A.innerIndexPtr());  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  s.x = const_cast<double*>(A.valuePtr());        // NOLINT(cppcoreguidelines-pro-type-const-cast)
  s.stype = 1;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

}  // namespace bdflat::kernels::detail
