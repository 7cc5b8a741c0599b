// Area-weighted distortion histogram (see render_histogram.h).
#include "render_histogram.h"

#include <algorithm>
#include <cmath>

namespace bdflat::cli {

Histogram area_histogram(const std::vector<double>& values,
                         const std::vector<double>& weights,
                         double lo,
                         double hi,
                         int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.fraction.assign(static_cast<size_t>(bins), 0.0);
  double total = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double w = weights[i];
    total += w;
    const double v = values[i];
    size_t bin = static_cast<size_t>(bins - 1);
    if (std::isnan(v) || v >= hi) {
      h.above += w;
    } else if (v > lo) {
      bin = std::min(bin, static_cast<size_t>((v - lo) / (hi - lo) * bins));
    } else {
      bin = 0;
    }
    h.fraction[bin] += w;
  }
  if (total > 0) {
    for (double& f : h.fraction) f /= total;
    h.above /= total;
  }
  return h;
}

MeasureSummary summarize_measure(const std::vector<double>& values,
                                 const std::vector<double>& weights) {
  MeasureSummary s;
  double total = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    s.max = std::max(s.max, values[i]);
    if (std::isfinite(values[i])) {
      s.mean += weights[i] * values[i];
      total += weights[i];
    }
  }
  if (total > 0) s.mean /= total;
  return s;
}

}  // namespace bdflat::cli
