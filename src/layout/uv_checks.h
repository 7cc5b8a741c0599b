// Per-face signed UV areas and flip counts of a parametrization, computed from the UVs
// alone (independent of how they were produced), for layout checks and the pipeline report.
// Signed area of (a, b, c): ½ (b − a) × (c − a); > 0 for a counter-clockwise image.
#pragma once

#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::layout {

struct UvAreaStats {
  std::vector<double> signed_area;             // per face, ½ (b − a) × (c − a) in UV units²
  mesh::Index num_flipped = 0;                 // faces with signed area < 0
  mesh::Index num_zero = 0;                    // faces with signed area == 0 (exactly degenerate)
  double total_area = 0.0;                     // Σ signed areas
  double min_area = 0.0;                       // min signed area (0 if there are no faces)
  mesh::Index min_area_face = mesh::kInvalid;  // argmin
};

// face_uvs[f][k] indexes uvs (e.g. CutMesh::face_cut_vertices with Layout::uvs, or
// Mesh::face_uvs with Mesh::uvs). Errors (kInvalidArgument) name the first face with an
// index out of range or a non-finite UV.
Expected<UvAreaStats> uv_face_areas(const std::vector<mesh::Tri>& face_uvs,
                                    const std::vector<mesh::Vec2>& uvs);

}  // namespace bdflat::layout
