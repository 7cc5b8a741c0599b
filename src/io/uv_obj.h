// UV output: an OBJ with the original `v` lines in input order, one `vt` per UV
// (cut-mesh vertex, %.17g so values round-trip exactly) and `f v/vt v/vt v/vt` in input
// face order. Written to a temporary file in the target directory and renamed over the
// target, so a failure never leaves a half-written file or destroys an existing one.
#pragma once

#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::io {

// Errors: kInvalidArgument (sizes / indices / non-finite UVs, nothing written),
// kIo (cannot create, write or rename; the target is left untouched).
[[nodiscard]] Status write_uv_obj(const std::string& path,
                                  const mesh::Mesh& mesh,
                                  const std::vector<mesh::Vec2>& uvs,
                                  const std::vector<mesh::Tri>& face_uvs);

}  // namespace bdflat::io
