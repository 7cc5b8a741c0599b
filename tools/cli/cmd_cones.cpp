// `bdflat cones MESH -o CONES [...]`: automatic cone placement (cone_placement.h) written
// in the sparse cone format `<vertex 0-based> <angle radians>` (io/cones.h), so the cones
// can be inspected, edited and given back to `bdflat param --cones`. Written to a temporary
// file and renamed into place. Exit codes: 0 written, 1 failed, 2 usage error.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "auto_cones_options.h"
#include "command.h"
#include "io/cones.h"
#include "io/output_path.h"
#include "io/read_mesh.h"
#include "output_check.h"
#include "pipeline/auto_cones.h"
#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsageHead =
    "usage: bdflat cones MESH -o CONES [options]\n"
    "  Places cones automatically and writes them as '<vertex> <angle>' lines (0-based vertex,\n"
    "  radians; every prescribed vertex that is not a flat interior vertex), readable by\n"
    "  bdflat param --cones CONES.\n"
    "  -o CONES              output file\n"
    "  --cones FILE          given cones to add to (Th_hat or sparse; Gauss-Bonnet not needed)\n"
    "  --cones-one-based     sparse vertex indices of FILE start at 1\n"
    "  --cones-curvature     values of FILE are curvatures K instead of angles\n"
    "  --report R.json       the placement report (cones, angles, why it stopped, seconds)\n";

int usage_error(const std::string& msg) { return cli::usage_error("cones", msg); }

int fail(const std::string& msg) { return failure("cones", msg); }

// The sparse file: the mesh, the placement's summary, then the targets (io/cones.h).
std::string cone_file_text(const std::string& mesh_path,
                           const mesh::Topology& topo,
                           const std::vector<double>& theta,
                           const nlohmann::json& report) {
  return io::sparse_cone_text(
      topo, theta,
      {"bdflat cones: " + mesh_path,
       std::to_string(report["num_cones"].get<size_t>()) + " placed cones, stop " +
           report["stop_reason"].get<std::string>() + ": " + report["message"].get<std::string>()});
}

int run_cones(const std::vector<std::string>& argv) {
  ArgSpec spec;
  spec.flags = {"--help", "-h", "--cones-one-based", "--cones-curvature"};
  spec.options = {"-o", "--cones", "--report"};
  add_auto_cone_options(&spec);
  Args a;
  std::string err;
  if (!parse_args(argv, spec, &a, &err)) return usage_error(err);
  if (a.has("--help") || a.has("-h")) {
    std::printf("%s%s", kUsageHead, kAutoConeUsage);
    return 0;
  }
  if (a.positional.size() != 1) return usage_error("expected exactly one MESH");
  if (!a.get("-o")) return usage_error("-o CONES is required");
  AutoConeOptions opt;
  if (std::string e = read_auto_cone_options(a, &opt); !e.empty()) return usage_error(e);
  if (std::string e = unwritable_output(a, {"-o", "--report"}); !e.empty()) return fail(e);
  if (std::string e = clashing_output(a, {"-o", "--report"}, {"--cones"}); !e.empty()) {
    return fail(e);
  }

  auto loaded = io::load_mesh(a.positional[0]);
  if (!loaded) return fail(loaded.error().message);
  const mesh::Topology& topo = loaded->topology;
  std::vector<double> given = io::flat_interior_targets(topo);
  if (auto path = a.get("--cones")) {
    io::ConeReadOptions ro;
    ro.one_based = a.has("--cones-one-based");
    ro.values_are_curvature = a.has("--cones-curvature");
    ro.check_gauss_bonnet = false;  // the placed cones complete Gauss-Bonnet
    auto c = io::read_cones(*path, topo, ro);
    if (!c) return fail(c.error().message);
    given = std::move(c->theta_hat);
  }
  auto placed = pipeline::place_auto_cones(loaded->mesh, topo, given, opt.settings,
                                           /*optimize_angles=*/false);  // the file has angles
  if (!placed) return fail(mesh_error_message(a.positional[0], placed.error()));
  const std::string out = *a.get("-o");
  if (auto w = io::write_text_file(
          out, cone_file_text(a.positional[0], topo, placed->theta_hat, placed->report), "cones");
      !w) {
    return fail(w.error().message);
  }
  if (auto path = a.get("--report")) {
    nlohmann::json j = {{"mesh", a.positional[0]}, {"output", out}};
    j["cone_placement"] = placed->report;
    if (auto w = io::write_text_file(*path, j.dump(2) + "\n", "report"); !w) {
      return fail(w.error().message);
    }
  }
  std::fprintf(stderr, "bdflat cones: %zu cones (%s: %s), %.3fs -> %s\n",
               placed->report["num_cones"].get<size_t>(),
               placed->report["stop_reason"].get<std::string>().c_str(),
               placed->report["message"].get<std::string>().c_str(),
               placed->report["seconds"].get<double>(), out.c_str());
  return 0;
}

const RegisterCommand kRegister("cones",
                                Command{"automatic cone placement (sparse cone file)", run_cones});

}  // namespace
}  // namespace bdflat::cli
