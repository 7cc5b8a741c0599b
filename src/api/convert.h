// Conversions between the public API's Eigen types (bdflat/bdflat.h) and the internal ones:
// Options → pipeline::Settings, (V, F) → mesh::Mesh with the shape checks the readers do
// implicitly, UV arrays ↔ vectors. Internal to src/api.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "bdflat/bdflat.h"
#include "cone_placement/cone_placement.h"
#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"

namespace bdflat::detail {

// Fills *s from o (num_faces < 0: per-face bounds are not checked). Errors name the field.
[[nodiscard]] bdflat::Status to_settings(const Options& o,
                                         int32_t num_faces,
                                         pipeline::Settings* s);

[[nodiscard]] cone_placement::Settings to_placement_settings(const AutoConeOptions& a);

// V (#V×3) and F (#F×3) into a Mesh; errors for wrong column counts only (indices, NaN,
// manifoldness are build_topology's, with its messages).
[[nodiscard]] Expected<mesh::Mesh> to_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

[[nodiscard]] Eigen::MatrixXd to_matrix(const std::vector<mesh::Vec2>& uv);
[[nodiscard]] Eigen::MatrixXi to_matrix(const std::vector<mesh::Tri>& tris);
[[nodiscard]] Expected<std::vector<mesh::Vec2>> to_uvs(const Eigen::MatrixXd& uv);
[[nodiscard]] Expected<std::vector<mesh::Tri>> to_tris(const Eigen::MatrixXi& F, const char* name);

}  // namespace bdflat::detail
