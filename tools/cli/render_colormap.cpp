// Distortion color scale (see render_colormap.h).
#include "render_colormap.h"

#include <algorithm>
#include <cmath>

namespace bdflat::cli {

const char* to_string(Measure m) noexcept {
  switch (m) {
    case Measure::kSqrtTau:
      return "sqrt_tau";
    case Measure::kK:
      return "k";
  }
  return "?";
}

std::optional<Measure> parse_measure(std::string_view s) {
  if (s == "sqrt_tau" || s == "tau") return Measure::kSqrtTau;
  if (s == "k") return Measure::kK;
  return std::nullopt;
}

MeasureScale measure_scale(Measure m) {
  switch (m) {
    case Measure::kSqrtTau:
      return {1.0, 4.0, 1.0, 5.0};
    case Measure::kK:
      return {0.0, 0.4, 0.0, 1.0};
  }
  return {0.0, 1.0, 0.0, 1.0};
}

double measure_value(const FaceDistortion& d, Measure m) {
  switch (m) {
    case Measure::kSqrtTau:
      return d.sqrt_tau();
    case Measure::kK:
      return d.k();
  }
  return 0.0;
}

Rgb colormap(double t) {
  // Piecewise linear through the stops of a jet-like scale: dark blue for "none".
  struct Stop {
    double t;
    Rgb c;
  };
  static constexpr std::array<Stop, 5> kStops{{{0.0, {0.0, 0.0, 0.5}},
                                               {0.15, {0.0, 0.0, 1.0}},
                                               {0.4, {0.0, 1.0, 1.0}},
                                               {0.65, {1.0, 1.0, 0.0}},
                                               {1.0, {1.0, 0.0, 0.0}}}};
  if (!(t > 0)) return kStops.front().c;  // t <= 0 (measure_color never passes NaN)
  if (t >= 1) return kStops.back().c;
  for (size_t i = 1; i < kStops.size(); ++i) {
    if (t <= kStops[i].t) {
      const double s = (t - kStops[i - 1].t) / (kStops[i].t - kStops[i - 1].t);
      Rgb c{};
      for (size_t j = 0; j < 3; ++j) c[j] = (1 - s) * kStops[i - 1].c[j] + s * kStops[i].c[j];
      return c;
    }
  }
  return kStops.back().c;
}

Rgb measure_color(double value, Measure m) {
  if (!std::isfinite(value)) return colormap(1.0);
  const MeasureScale s = measure_scale(m);
  return colormap((value - s.no_distortion) / (s.saturated - s.no_distortion));
}

}  // namespace bdflat::cli
