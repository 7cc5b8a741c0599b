// The automatic-cone options shared by `bdflat param --auto-cones` and `bdflat cones`:
// parsing of --auto-cones --cone-sigma --max-cones --cone-quantum into
// cone_placement::Settings, and the step that turns (mesh, topology, given targets)
// into the final targets plus the report object "cone_placement".
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "cone_placement/cone_placement.h"
#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::cli {

struct AutoConeOptions {
  bool enabled = false;  // --auto-cones (bdflat cones: always)
  cone_placement::Settings settings;
};

// Help lines for the four options (for the subcommands' usage text).
extern const char* const kAutoConeUsage;

// Adds --auto-cones (flag) and --cone-sigma, --max-cones, --cone-quantum (values) to spec.
void add_auto_cone_options(ArgSpec* spec);

// Fills *out; returns "" or the usage error. --cone-quantum takes a number (radians) or
// [a*]pi[/b], e.g. pi/2.
std::string read_auto_cone_options(const Args& args, AutoConeOptions* out);

// Parses "1.5708", "pi/2", "2pi", "2*pi/3"; nullopt if malformed.
std::optional<double> parse_angle(const std::string& text);

struct AutoConeOutcome {
  std::vector<double> theta_hat;  // given targets plus the placed cones (NaN = free)
  nlohmann::json report;          // cones, angles, stop reason, seconds, ...
};

// given_theta: the targets read from --cones (NaN = free), or per-vertex defaults (interior
// 2π, boundary free) when none were given. Errors: placement failures (cone_placement.h).
Expected<AutoConeOutcome> place_auto_cones(const mesh::Mesh& mesh,
                                           const mesh::Topology& topo,
                                           const std::vector<double>& given_theta,
                                           const cone_placement::Settings& settings);

}  // namespace bdflat::cli
