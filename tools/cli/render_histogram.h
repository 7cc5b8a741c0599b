// Area-weighted histogram of a per-face distortion measure over a fixed axis, as in the
// paper's figures [CLW16 §9.1: sqrt(tau) over [1, 5], k over [0, 1)], and its summary
// (max, area-weighted mean).
#pragma once

#include <vector>

namespace bdflat::cli {

struct Histogram {
  double lo = 0, hi = 1;
  std::vector<double> fraction;  // per bin: area fraction; values >= hi (and +inf) land in the
                                 // last bin, values < lo in the first
  double above = 0;              // area fraction with value >= hi (included in the last bin)
};

// bins >= 1, hi > lo; weights >= 0 (faces of zero weight count for nothing).
Histogram area_histogram(const std::vector<double>& values,
                         const std::vector<double>& weights,
                         double lo,
                         double hi,
                         int bins);

struct MeasureSummary {
  double max = 0;   // +inf if some face is flipped / degenerate
  double mean = 0;  // area-weighted over faces with a finite value
};
MeasureSummary summarize_measure(const std::vector<double>& values,
                                 const std::vector<double>& weights);

}  // namespace bdflat::cli
