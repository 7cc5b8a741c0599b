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

// Which bound a value is: σa ≤ X, σb ≥ X or K ≤ X.
enum class BoundKind { kMaxSigma, kMinSigma, kMaxK };

// X^2, the form variants::FaceBounds holds, for a bound X: the rule of --max-sigma /
// --min-sigma (X > 0) and --max-k (X > 1) for the CLI, the API and the bounds file alike.
// A square past the doubles keeps the bound's meaning where every face meets it:
// σa² <= inf; σb >= X when X² is 0, since a positive σb² is >= 4.9e-324, so σb >= 2.2e-162 > X.
// kInvalidArgument "NAME must be > 0" (> 1 for K; also NaN), or where no face can meet it
// (max: X² = 0; min: X² = inf) "NAME SHOWN: no face can meet it (its square underflows to 0 /
// overflows in double precision)"; SHOWN is the value as the caller's user wrote it.
[[nodiscard]] Expected<double> squared_bound(double x,
                                             BoundKind kind,
                                             std::string_view name,
                                             std::string_view shown);

// Errors: kIo (unreadable), kParse ("path:line: what").
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> read_face_bounds(const std::string& path,
                                                                           int num_faces);
[[nodiscard]] Expected<std::vector<variants::FaceBounds>> parse_face_bounds(
    std::string_view text, const std::string& source, int num_faces);

}  // namespace bdflat::pipeline
