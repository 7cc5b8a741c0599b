// The automatic-cone options shared by `bdflat param --auto-cones` and `bdflat cones`:
// parsing of --auto-cones --cone-sigma --max-cones --cone-quantum (and param's
// --cone-angles) into cone_placement::Settings; the step itself is pipeline/auto_cones.h.
#pragma once

#include <optional>
#include <string>

#include "args.h"
#include "cone_placement/cone_placement.h"

namespace bdflat::cli {

struct AutoConeOptions {
  bool enabled = false;  // --auto-cones (bdflat cones: always)
  cone_placement::Settings settings;
  // param --cone-angles optimized|placed: the placed cones' angles are left free in the
  // parametrization, so the variant's optimization chooses them with the metric (the
  // default), or fixed at the placement's conformal angles (always so with a quantum).
  bool optimize_angles = true;
  // param --cone-prune: place twice the cones and keep the least flat of the variant's
  // angles over two more runs (pipeline/cone_pruning.h); needs optimized angles.
  bool prune = false;
};

// Help lines for the four options (for the subcommands' usage text), and param's
// --cone-angles.
extern const char* const kAutoConeUsage;
extern const char* const kConeAngleUsage;

// Adds --auto-cones (flag) and --cone-sigma, --max-cones, --cone-quantum (values) to spec.
void add_auto_cone_options(ArgSpec* spec);

// Adds param's --cone-angles (value) and --cone-prune (flag).
void add_cone_angle_option(ArgSpec* spec);

// Fills *out; returns "" or the usage error. --cone-quantum takes a number (radians) or
// [a*]pi[/b], e.g. pi/2.
std::string read_auto_cone_options(const Args& args, AutoConeOptions* out);

// Parses "1.5708", "pi/2", "2pi", "2*pi/3"; nullopt if malformed.
std::optional<double> parse_angle(const std::string& text);

}  // namespace bdflat::cli
