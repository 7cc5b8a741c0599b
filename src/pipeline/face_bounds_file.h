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

// X^2, the form variants::FaceBounds holds, for a bound X > 0 on sigma_a or K (is_max) or on
// sigma_b. A square past the doubles keeps the bound's meaning where every face meets it:
// sigma_a^2 <= inf; sigma_b >= X when X^2 is 0, since a positive sigma_b^2 is >= 4.9e-324,
// so sigma_b >= 2.2e-162 > X. Where no face can meet it (max: X^2 = 0; min: X^2 = inf) it is
// kInvalidArgument "no face can meet it (its square underflows to 0 / overflows in double
// precision)", for the caller to prefix with the option or file line.
[[nodiscard]] Expected<double> squared_bound(double x, bool is_max);

// Errors: kIo (unreadable), kParse ("path:line: what").
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> read_face_bounds(const std::string& path,
                                                                           int num_faces);
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> parse_face_bounds(
    std::string_view text, const std::string& source, int num_faces);

}  // namespace bdflat::pipeline
