// auto_cones_options.h: option parsing and the placement step with its report object.
#include "auto_cones_options.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include "usage.h"

namespace bdflat::cli {

const char* const kAutoConeUsage =
    "  --auto-cones          place cones automatically (added to --cones if given): greedy on\n"
    "                        the conformal scale factor u (Poisson solve, cone where |u| is\n"
    "                        largest) until e^((max u - min u)/2) <= --cone-sigma\n"
    "  --cone-sigma X        target scale distortion of the conformal map with the cones (> 1,\n"
    "                        default 2); the V1 result's max sqrt(tau) is at most about this\n"
    "  --max-cones N         at most N placed cones (default 64)\n"
    "  --cone-quantum Q      cone angles multiples of Q (radians or pi/k, e.g. pi/2),\n"
    "                        Gauss-Bonnet kept exact\n";

const char* const kConeAngleUsage =
    "  --cone-angles A       optimized (default): the placed cones' angles are free, chosen\n"
    "                        by the variant's optimization with the metric (the report's\n"
    "                        targets give them); placed: fixed at the placement's angles\n"
    "                        (always so with --cone-quantum)\n"
    "  --cone-prune          better positions for the same count, at three more runs: place\n"
    "                        twice the cones, keep those whose optimized angles are least\n"
    "                        flat, run again from that metric, down to the placed count\n"
    "  --save-cones FILE     the map's cones in the sparse format (optimized angles included),\n"
    "                        for --cones in a later run; written also when not flat\n";

void add_auto_cone_options(ArgSpec* spec) {
  spec->flags.insert("--auto-cones");
  spec->options.insert({"--cone-sigma", "--max-cones", "--cone-quantum"});
}

void add_cone_angle_option(ArgSpec* spec) {
  spec->options.insert("--cone-angles");
  spec->flags.insert("--cone-prune");
}

std::optional<double> parse_angle(const std::string& text) {
  const double pi = std::acos(-1.0);
  auto number = [](const std::string& s, double* x) {
    if (s.empty()) return false;
    char* end = nullptr;
    *x = std::strtod(s.c_str(), &end);
    return *end == '\0' && std::isfinite(*x);
  };
  const size_t p = text.find("pi");
  double x = 0;
  if (p == std::string::npos) return number(text, &x) ? std::optional<double>(x) : std::nullopt;
  std::string head = text.substr(0, p), tail = text.substr(p + 2);
  if (!head.empty() && head.back() == '*') head.pop_back();
  double a = 1, b = 1;
  if (!head.empty() && !number(head, &a)) return std::nullopt;
  if (!tail.empty() && (tail[0] != '/' || !number(tail.substr(1), &b) || b == 0)) {
    return std::nullopt;
  }
  return a * pi / b;
}

std::string read_auto_cone_options(const Args& args, AutoConeOptions* out) {
  std::string err;
  out->enabled = args.has("--auto-cones");
  if (auto x = args.get_double("--cone-sigma", &err)) out->settings.cone_sigma = *x;
  if (auto n = args.get_int("--max-cones", &err)) {
    if (*n < 0 || *n > std::numeric_limits<int32_t>::max()) return "--max-cones must be >= 0";
    out->settings.max_cones = static_cast<int32_t>(*n);
  }
  if (!err.empty()) return err;
  if (auto q = args.get("--cone-quantum")) {
    auto x = parse_angle(*q);
    if (!x) return "--cone-quantum: '" + *q + "' is not an angle (radians or e.g. pi/2)";
    out->settings.quantum = *x;
  }
  if (auto a = args.get("--cone-angles")) {
    if (*a != "optimized" && *a != "placed") {
      return "--cone-angles must be optimized or placed (got '" + *a + "')";
    }
    out->optimize_angles = *a == "optimized";
    if (out->optimize_angles && out->settings.quantum != 0) {
      return "--cone-angles optimized cannot keep --cone-quantum angles (they stay placed)";
    }
  } else if (out->settings.quantum != 0) {
    out->optimize_angles = false;
  }
  out->prune = args.has("--cone-prune");
  if (out->prune && (!out->enabled || !out->optimize_angles)) {
    return "--cone-prune needs --auto-cones with optimized cone angles (not --cone-angles placed "
           "or --cone-quantum)";
  }
  if (auto v = out->settings.validate(); !v) {
    return option_words(v.error().message, {{"cone_sigma", "--cone-sigma"},
                                            {"max_cones", "--max-cones"},
                                            {"quantum must", "--cone-quantum must"}});
  }
  return "";
}

}  // namespace bdflat::cli
