// UV normalization: a layout comes out in mesh units (the flat metric's lengths are those of
// the 3D mesh up to the distortion), so a texture of unit size repeats many times over it.
// normalize_uvs fits the UVs into the unit square [0,1]^2 with one uniform scale (the aspect
// ratio and every angle are kept; flips and seams are unchanged).
#pragma once

#include <vector>

#include "mesh/mesh.h"

namespace bdflat::layout {

// Translates the bounding box's lower-left corner to (0, 0) and scales by 1 / max(width,
// height), so the longer side spans [0, 1]. Returns the scale applied (1 for an empty set or
// a single point, which are left at the origin). All components share one scale and box.
double normalize_uvs(std::vector<mesh::Vec2>* uvs);

}  // namespace bdflat::layout
