// Per-face distortion bounds file [CLW16 §6.2.3]: one line per listed face,
//   <face index, 0-based> <max sigma_a | -> <min sigma_b | -> <max K | ->
// ('-' = no bound on that quantity, '#' starts a comment, unlisted faces: no bound).
// Values are the unsquared bounds (σa ≤ X → Ca = X²; σb ≥ X → Cb = X²; K ≤ X → CK = X²).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kernels/expected.h"
#include "variants/variant.h"

namespace bdflat::pipeline {

// Errors: kIo (unreadable), kParse ("path:line: what").
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> read_face_bounds(const std::string& path,
                                                                           int num_faces);
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> parse_face_bounds(
    std::string_view text, const std::string& source, int num_faces);

}  // namespace bdflat::pipeline
