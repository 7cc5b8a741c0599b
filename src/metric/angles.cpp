// Corner angles and their derivatives from squared lengths [CLW16 App. C]:
//   α_k = atan2(4·Area, l_i + l_j − l_k)  (tan α_k = 4 Area/(l_i + l_j − l_k)),
// 16·Area² = T²(l) from metric::t_squared (fma, accurate for slivers). Unlike
// arccos((l_i + l_j − l_k)/(2 sqrt(l_i l_j))) this keeps full relative accuracy for
// angles near 0 and π.
#include "metric/angles.h"

#include <algorithm>
#include <cmath>

#include "metric/eft.h"

namespace bdflat::metric {

const char* to_string(TriangleCheck c) noexcept {
  switch (c) {
    case TriangleCheck::kValid:
      return "valid";
    case TriangleCheck::kNonFinite:
      return "non-finite squared length";
    case TriangleCheck::kNonPositiveLength:
      return "non-positive squared length";
    case TriangleCheck::kDegenerate:
      return "degenerate (triangle equality holds)";
    case TriangleCheck::kViolated:
      return "triangle inequality violated";
  }
  return "unknown";
}

TriangleCheck check_triangle(const Sq3& l) {
  for (double x : l) {
    if (!std::isfinite(x)) return TriangleCheck::kNonFinite;
  }
  for (double x : l) {
    if (!(x > 0.0)) return TriangleCheck::kNonPositiveLength;
  }
  const double t2 = t_squared(l);
  if (t2 > 0.0) return TriangleCheck::kValid;
  return t2 == 0.0 ? TriangleCheck::kDegenerate : TriangleCheck::kViolated;
}

double triangle_area(const Sq3& l) { return 0.25 * std::sqrt(std::max(t_squared(l), 0.0)); }

namespace {
// l_i + l_j − l_k for (i, j) the other two indices, summed error-free.
double cos_numerator(const Sq3& l, int k) {
  return detail::sum3(l[(k + 1) % 3], l[(k + 2) % 3], -l[k]);
}
}  // namespace

std::array<double, 3> corner_angles(const Sq3& l) {
  const double four_area = std::sqrt(std::max(t_squared(l), 0.0));
  std::array<double, 3> a;
  for (int k = 0; k < 3; ++k) a[k] = std::atan2(four_area, cos_numerator(l, k));
  return a;
}

std::array<double, 3> corner_cotangents(const Sq3& l) {
  // cot α_k = cos/sin = ((l_i+l_j−l_k)/(2√(l_i l_j))) / (2 Area/√(l_i l_j)).
  const double four_area = std::sqrt(std::max(t_squared(l), 0.0));
  std::array<double, 3> c;
  for (int k = 0; k < 3; ++k) c[k] = cos_numerator(l, k) / four_area;
  return c;
}

std::array<std::array<double, 3>, 3> angle_gradients(const Sq3& l) {
  // l_k = l_i + l_j − 2√(l_i l_j) cos α_k  ⇒  ∂l_k/∂α_k = 2√(l_i l_j) sin α_k = 4 Area, so
  // ∂α_k/∂l_k = 1/(4 Area). For j ≠ k [CLW16 App. C, per triangle]:
  // ∂α_k/∂l_j = −(l_k + l_j − l_i)/(8 Area l_j) = −cot α_i/(2 l_j), i the third corner.
  const double four_area = std::sqrt(std::max(t_squared(l), 0.0));
  const std::array<double, 3> cot = corner_cotangents(l);
  std::array<std::array<double, 3>, 3> d{};
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      if (j == k) {
        d[k][j] = 1.0 / four_area;
      } else {
        const int i = 3 - k - j;
        d[k][j] = -cot[i] / (2.0 * l[j]);
      }
    }
  }
  return d;
}

AngleData angle_data(const Sq3& l) {
  const double four_area = std::sqrt(std::max(t_squared(l), 0.0));
  AngleData r;
  std::array<double, 3> num;
  for (int k = 0; k < 3; ++k) {
    num[k] = cos_numerator(l, k);
    r.angle[k] = std::atan2(four_area, num[k]);
    r.cot[k] = num[k] / four_area;
  }
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 3; ++j) {
      r.d_angle[k][j] = j == k ? 1.0 / four_area : -r.cot[3 - k - j] / (2.0 * l[j]);
    }
  }
  return r;
}

}  // namespace bdflat::metric
