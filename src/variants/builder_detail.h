// Internal helpers of ProblemBuilder: triplet assembly of the curvature rows and value-slot
// lookup in a compressed column-major matrix (for the fixed-pattern refill, docs/design.md §2).
#pragma once

#include <Eigen/SparseCore>
#include <cstdint>
#include <vector>

#include "curvature/curvature.h"
#include "mesh/mesh.h"

namespace bdflat::variants::detail {

using Triplet = Eigen::Triplet<double, int32_t>;

// Index into M.valuePtr() of entry (row, col); -1 if it is not in the pattern.
int32_t find_entry(const curvature::SparseMatrix& M, int32_t row, int32_t col);

// For constrained vertex number c (vertex constrained[c]) and every nonzero (v, j) of J's
// row v: entries (stride·c + i, j) for i < stride (placeholder value 1, explicit), and, if
// u_col >= 0, (stride·c + i, u_col) = −1. Rows are 2c ("+") and 2c+1 ("−") for stride 2.
void add_jacobian_pattern(const curvature::SparseMatrix& J,
                          const std::vector<mesh::Index>& constrained,
                          mesh::Index num_vertices,
                          int32_t stride,
                          int32_t u_col,
                          std::vector<Triplet>* trip);

}  // namespace bdflat::variants::detail
