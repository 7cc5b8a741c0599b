// DIR/summary.md of a batch: counts flat / not flat / error, the SCP iteration statistics
// and histogram in the form of [CLW16 §9.2, Figure 9] (mean, median, max), the time and
// memory distribution, distortion of the flat results, the models by status, and a table
// with a thumbnail per model.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bdflat::cli {

// rows: the current rows (batch_row.h columns); dir: where the thumbnails' paths are
// relative to (the summary sits in dir).
std::string summary_markdown(const std::vector<nlohmann::json>& rows, const std::string& dir);

// Quantile q in [0, 1] of `v` (linear interpolation between order statistics; v not empty).
double quantile(std::vector<double> v, double q);

}  // namespace bdflat::cli
