// Least-squares conformal layout of a metric that is NOT flat [CLW16 §9.2; Lévy, Petitjean,
// Ray, Maillot 2002, "LSCM"]: the partially flat metric of a run that stopped early still has
// bounded distortion, but developing it triangle by triangle (layout.h) accumulates its
// curvature into huge length errors and flips. Here every face keeps only its shape: its
// corners in a local frame from its three squared lengths, and the UVs of the cut mesh
// minimize Σ_f |Σ_j W_fj U_j|² / (2 A_f) with W_fj = p_{j+2} − p_{j+1} (complex, local frame),
// which is zero exactly when every face maps by a similarity [LSCM Eq. 5]. Two vertices of
// the first face of each component are pinned (to its local frame), which removes the
// similarity null space; the rest is one SPD solve (CHOLMOD) of the normal equations.
// Invariant: on a flat metric the result is the exact layout up to rigid motion.
#pragma once

#include <vector>

#include "kernels/expected.h"
#include "layout/cut_mesh.h"
#include "layout/layout.h"
#include "mesh/mesh.h"

namespace bdflat::layout {

// UVs per cut vertex from ell_sq (one squared length per edge, each face a valid triangle),
// components in a row as layout_from_lengths() places them, then check_layout(): the report
// says honestly how far the map is from the metric (length errors, flips). Errors as
// layout_from_lengths(), plus kNumerical when the factorization fails.
Expected<Layout> lscm_layout_from_lengths(const mesh::Topology& topo,
                                          const CutMesh& cut_mesh,
                                          const std::vector<double>& ell_sq,
                                          const Settings& settings = {});

}  // namespace bdflat::layout
