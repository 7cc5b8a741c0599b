// What a picture of a UV map needs, derived from the UV OBJ alone (plus, optionally, the
// original mesh for positions): per-face distortion, the seams (edges whose two sides use
// different `vt`), the boundary edges, and the cones (interior vertices whose UV angle sum
// differs from 2pi) [CLW16 §4.1: the cut graph runs through every cone].
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "render_distortion.h"

namespace bdflat::cli {

struct RenderCone {
  mesh::Index vertex = 0;
  double angle = 0;  // UV angle sum (radians)
};

struct RenderInput {
  mesh::Mesh mesh;  // positions, faces, uvs, face_uvs
  mesh::Topology topology;
  std::vector<FaceDistortion> distortion;  // per face
  // Halfedges to draw as lines: one per seam edge side (both sides are listed, each is
  // drawn in its own face's UV chart) and one per boundary edge.
  std::vector<mesh::Index> seam_halfedges;
  std::vector<mesh::Index> boundary_halfedges;
  std::vector<RenderCone> cones;
  mesh::Index num_seam_edges = 0;
  mesh::Index num_flips = 0;  // faces with det J <= 0
};

// A vertex whose UV angle sum differs from 2pi by more than this is drawn as a cone (a
// not-flat layout shows its remaining curvature this way too).
inline constexpr double kConeAngleTolerance = 1e-3;

// Reads `uv_obj` (OBJ with `f v/vt`); with `mesh_path`, positions come from that mesh,
// which must have the same vertex count and faces. Errors name the file.
Expected<RenderInput> load_render_input(const std::string& uv_obj,
                                        const std::optional<std::string>& mesh_path);

// Seams, boundary and cones of a mesh with UVs and its topology (used by load_render_input).
void find_seams_and_cones(RenderInput* input);

}  // namespace bdflat::cli
