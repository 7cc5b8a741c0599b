// Corner angles, cotangents and angle derivatives of a triangle given by squared edge
// lengths [CLW16 §5, App. C]; entry k of every array belongs to corner k, opposite l[k].
// Angles use α_k = atan2(4·Area, l_i + l_j − l_k) with 16·Area² = T²(l) evaluated with
// error-free fma products (metric::t_squared), accurate for slivers (no arccos).
#pragma once

#include <array>

#include "metric/triangle_metric.h"

namespace bdflat::metric {

enum class TriangleCheck {
  kValid,              // all l > 0, finite, strict triangle inequality (T² > 0)
  kNonFinite,          // some l is NaN or ±inf
  kNonPositiveLength,  // some l <= 0
  kDegenerate,         // T² == 0: the lengths satisfy a triangle equality (flat triangle)
  kViolated,           // T² < 0: the triangle inequality fails
};
const char* to_string(TriangleCheck c) noexcept;

[[nodiscard]] TriangleCheck check_triangle(const Sq3& l);

// Area from squared lengths, sqrt(max(T², 0))/4.
[[nodiscard]] double triangle_area(const Sq3& l);

// Corner angles α_k (radians, sum π up to rounding) of a valid triangle. For T² <= 0 the
// angles of the degenerate limit (0 or π) are returned; check_triangle first.
[[nodiscard]] std::array<double, 3> corner_angles(const Sq3& l);

// cot α_k = (l_i + l_j − l_k) / (4·Area), (i, j) the other two indices. +inf-free only for
// valid triangles.
[[nodiscard]] std::array<double, 3> corner_cotangents(const Sq3& l);

// D[k][j] = ∂α_k/∂l_j (l = squared lengths) [CLW16 App. C]:
//   ∂α_k/∂l_k = 1/(4·Area) = 1/T,   ∂α_k/∂l_j = −cot α_i / (2 l_j)  (j ≠ k, i the third).
// Columns sum to zero (Σ_k α_k = π) and D·l = 0 (scale invariance).
[[nodiscard]] std::array<std::array<double, 3>, 3> angle_gradients(const Sq3& l);

// Angles, cotangents and D = ∂α/∂l of one triangle in a single pass (one T² evaluation);
// the same values as corner_angles / corner_cotangents / angle_gradients.
struct AngleData {
  std::array<double, 3> angle{};
  std::array<double, 3> cot{};
  std::array<std::array<double, 3>, 3> d_angle{};  // d_angle[k][j] = ∂α_k/∂l_j
};
[[nodiscard]] AngleData angle_data(const Sq3& l);

}  // namespace bdflat::metric
