#include "cone_options.h"

#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kFlags[] = {"--cones-one-based", "--cones-curvature", "--cones-renormalize"};
constexpr const char* kValued[] = {"--cones-format", "--cones-tolerance"};

}  // namespace

const char* const kConeOptionsHelp =
    "  --cones FILE          target angles: Th_hat (one per vertex, file order) or sparse\n"
    "                        '<vertex> <angle>' lines, radians, 0-based. Without: interior\n"
    "                        vertices flat, boundary free\n"
    "  --cones-one-based     sparse vertex indices count from 1 (OBJ numbering)\n"
    "  --cones-curvature     values are curvatures 2pi - angle (pi - angle on the boundary)\n"
    "  --cones-renormalize   spread a print-rounding Gauss-Bonnet residual (< 1e-4) over them\n"
    "  --cones-format F      auto (default), th_hat or sparse\n"
    "  --cones-tolerance X   Gauss-Bonnet tolerance in radians (default 1e-6)\n";

void add_cone_options(ArgSpec* spec) {
  spec->options.insert("--cones");
  for (const char* f : kFlags) spec->flags.insert(f);
  for (const char* o : kValued) spec->options.insert(o);
}

std::string read_cone_options(const Args& args, io::ConeReadOptions* o) {
  if (!args.has("--cones")) {
    for (const char* f : kFlags) {
      if (args.has(f)) return std::string(f) + " needs --cones FILE";
    }
    for (const char* f : kValued) {
      if (args.has(f)) return std::string(f) + " needs --cones FILE";
    }
  }
  o->one_based = args.has("--cones-one-based");
  o->values_are_curvature = args.has("--cones-curvature");
  o->renormalize = args.has("--cones-renormalize");
  if (auto f = args.get("--cones-format")) {
    if (*f == "auto") {
      o->format = io::ConeFormat::kAuto;
    } else if (*f == "th_hat") {
      o->format = io::ConeFormat::kThHat;
    } else if (*f == "sparse") {
      o->format = io::ConeFormat::kSparse;
    } else {
      return "--cones-format must be auto, th_hat or sparse (got '" + *f + "')";
    }
  }
  std::string error;
  if (auto tol = args.get_double("--cones-tolerance", &error)) {
    if (!(*tol >= 0)) return "--cones-tolerance must be >= 0";
    o->gauss_bonnet_tolerance = *tol;
  }
  if (!error.empty()) return error;
  if (auto v = o->validate(); !v) {
    return option_words(v.error().message, {{"gauss_bonnet_tolerance", "--cones-tolerance"}});
  }
  return "";
}

}  // namespace bdflat::cli
