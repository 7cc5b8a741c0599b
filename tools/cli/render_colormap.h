// The paper's distortion color scale [CLW16 §9.1]: dark blue at no distortion (sqrt(tau) = 1,
// k = 0) through cyan and yellow to red at high distortion (sqrt(tau) >= 4, k >= 0.4), and
// the histogram ranges of its figures (sqrt(tau) in [1, 5], k in [0, 1)).
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "render_distortion.h"

namespace bdflat::cli {

enum class Measure {
  kSqrtTau,  // isometric distortion sqrt(tau) = max(sigma_a, 1/sigma_b)
  kK,        // conformal distortion k = (sigma_a - sigma_b) / (sigma_a + sigma_b)
};
const char* to_string(Measure m) noexcept;  // "sqrt_tau", "k"
std::optional<Measure> parse_measure(std::string_view s);

struct MeasureScale {
  double no_distortion;  // dark blue (1 for sqrt(tau), 0 for k)
  double saturated;      // red from here on (4, 0.4)
  double hist_min;       // histogram axis (1, 0)
  double hist_max;       // (5, 1)
};
MeasureScale measure_scale(Measure m);

double measure_value(const FaceDistortion& d, Measure m);

using Rgb = std::array<double, 3>;
// t in [0, 1] (clamped) -> dark blue, blue, cyan, yellow, red.
Rgb colormap(double t);
// The color of a measure value on its scale (NaN / inf: red).
Rgb measure_color(double value, Measure m);

}  // namespace bdflat::cli
