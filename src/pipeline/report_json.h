// JSON form of a pipeline::Report (nlohmann/json): effective settings, per-iteration log,
// distortion statistics, flips, worst angle error, timings by stage and "status"
// ("flat" | "not_flat" | "error"). Non-finite numbers are written as null.
#pragma once

#include <nlohmann/json.hpp>

#include "pipeline/pipeline.h"

namespace bdflat::pipeline {

[[nodiscard]] nlohmann::json settings_json(const Settings& s);
[[nodiscard]] nlohmann::json report_json(const Report& r);

}  // namespace bdflat::pipeline
