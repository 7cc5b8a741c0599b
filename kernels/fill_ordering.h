// Fill-reducing symmetric orderings of a sparse pattern through CHOLMOD's ordering routines
// (METIS_NodeND with an etree postorder, CHOLMOD's nested dissection, AMD), for factorization
// packages that take a given pivot order (kernels/quasidefinite_ldl.h). Deterministic: the
// same pattern gives the same order on every run and thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/expected.h"
#include "kernels/spd_factorization.h"

namespace bdflat::kernels {

// Pivot order of the symmetric matrix whose upper triangle (CSC, square) is `upper`: the
// result p has p[k] = i when row/column i is eliminated k-th (a permutation of 0..n-1).
// kAuto / kNatural: AMD / identity. Values are ignored.
[[nodiscard]] Expected<std::vector<int32_t>> fill_reducing_order(const SparseMatrix& upper,
                                                                 Ordering ordering);

}  // namespace bdflat::kernels
