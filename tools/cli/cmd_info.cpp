// `bdflat info MESH [--cones FILE ...]`: validate a mesh (and a cone prescription) and
// print its statistics: counts, components, boundary loops, genus, Euler characteristic,
// minimum 3D corner angle; with cones their count, angle range and Gauss-Bonnet residual
// [CLW16 Eq. 4]. Exit codes: 0 valid, 1 invalid or unreadable input (one line on stderr,
// "bdflat info: <file>:<line>: <what>"), 2 usage errors.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "cone_options.h"
#include "curvature/curvature.h"
#include "io/cones.h"
#include "io/read_mesh.h"
#include "kernels/blas_info.h"
#include "usage.h"

#ifndef BDFLAT_VERSION
#define BDFLAT_VERSION "unknown"
#endif

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat info MESH [--cones FILE [cone options]] [--triangulate] [--json]\n"
    "       bdflat info --version\n"
    "  Validates MESH (.obj, .off, .ply: manifold, oriented, no degenerate triangles) and\n"
    "  prints vertices, edges, faces, components, boundary loops, genus, Euler\n"
    "  characteristic and the minimum corner angle; with --cones the convention the file was\n"
    "  read with, its cones and the Gauss-Bonnet residual.\n";

constexpr const char* kUsageTail =
    "  --triangulate         fan-triangulate polygon faces (default: a polygon is an error)\n"
    "  --json                print one JSON object instead of text\n"
    "  --version             print the bdflat version and the loaded BLAS\n"
    "  Exit code: 0 valid input, 1 invalid or unreadable input, 2 usage error.\n";

constexpr const char* kCommand = "info";

int usage_error(const std::string& msg) { return cli::usage_error(kCommand, msg); }

int input_error(const std::string& msg) { return failure(kCommand, msg); }

int print_version() {
  const kernels::BlasInfo blas = kernels::loaded_blas();
  std::printf("bdflat %s\nBLAS: %s (%s)%s%s\n", BDFLAT_VERSION, blas.vendor.c_str(),
              blas.library_path.empty() ? "path unknown" : blas.library_path.c_str(),
              blas.config.empty() ? "" : ", ", blas.config.c_str());
  return 0;
}

// Smallest interior angle of any triangle, in degrees (from its edge lengths).
double min_corner_angle_deg(const io::LoadedMesh& lm) {
  auto e = curvature::squared_lengths_from_positions(lm.topology, lm.mesh.positions);
  if (!e) return std::nan("");
  return curvature::smallest_corner(lm.topology, *e).angle * 180.0 / M_PI;
}

// The mesh's warnings, and a face no metric can start from (a sliver, which param and cones
// refuse) as one more: the mesh is valid as a mesh, its statistics are still printed.
std::vector<std::string> mesh_warnings(const io::LoadedMesh& lm) {
  std::vector<std::string> w = lm.mesh.warnings;
  if (auto e0 = curvature::input_metric(lm.topology, lm.mesh.positions); !e0) {
    w.push_back(mesh_error_message(lm.mesh.source, e0.error()));
  }
  return w;
}

nlohmann::json mesh_json(const io::LoadedMesh& lm) {
  const mesh::Topology& t = lm.topology;
  mesh::Index unref = 0;
  for (uint8_t r : t.vertex_referenced) unref += r == 0 ? 1 : 0;
  nlohmann::json comps = nlohmann::json::array();
  for (mesh::Index c = 0; c < t.num_components; ++c) {
    const auto sc = static_cast<size_t>(c);
    comps.push_back({{"euler_characteristic", t.component_euler[sc]},
                     {"genus", t.component_genus[sc]},
                     {"boundary_loops", t.component_boundary_loops[sc]}});
  }
  return {{"mesh", lm.mesh.source},
          {"vertices", t.num_vertices},
          {"unreferenced_vertices", unref},
          {"edges", t.num_edges},
          {"faces", t.num_faces},
          {"components", t.num_components},
          {"boundary_loops", t.boundary_loops.size()},
          {"genus", t.genus()},
          {"euler_characteristic", t.euler_characteristic()},
          {"min_corner_angle_deg", min_corner_angle_deg(lm)},
          {"component_stats", comps},
          {"warnings", mesh_warnings(lm)}};
}

nlohmann::json cones_json(const std::string& file,
                          const io::ConeTargets& c,
                          const mesh::Topology& topo) {
  auto num_or_null = [](double x) {
    return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x);
  };
  nlohmann::json first = nlohmann::json::array();
  for (mesh::Index v : io::first_cones(c, topo, 5)) {
    first.push_back({{"vertex", v}, {"angle", c.theta_hat[static_cast<size_t>(v)]}});
  }
  return {{"file", file},
          {"format", io::to_string(c.format)},
          {"prescribed", c.num_prescribed},
          {"free", c.num_free},
          {"count", c.num_cones},
          {"min_angle", num_or_null(c.min_cone_angle)},
          {"max_angle", num_or_null(c.max_cone_angle)},
          {"gauss_bonnet_checked", c.gauss_bonnet_checked},
          {"gauss_bonnet_residual", c.gauss_bonnet_residual},
          {"renormalized_by", c.renormalized_by},
          {"convention", io::describe_convention(c)},
          {"first_cones", first},
          {"warnings", c.warnings}};
}

void print_text(const nlohmann::json& j) {
  std::printf("mesh                  %s\n", j["mesh"].get<std::string>().c_str());
  std::printf("vertices              %d", j["vertices"].get<int>());
  if (j["unreferenced_vertices"].get<int>() > 0)
    std::printf(" (%d unreferenced)", j["unreferenced_vertices"].get<int>());
  std::printf("\nedges                 %d\nfaces                 %d\ncomponents            %d\n",
              j["edges"].get<int>(), j["faces"].get<int>(), j["components"].get<int>());
  std::printf("boundary loops        %d\ngenus                 %d\neuler characteristic  %d\n",
              j["boundary_loops"].get<int>(), j["genus"].get<int>(),
              j["euler_characteristic"].get<int>());
  std::printf("min corner angle      %.6g deg\n", j["min_corner_angle_deg"].get<double>());
  if (j["components"].get<int>() > 1) {
    int c = 0;
    for (const auto& s : j["component_stats"]) {
      std::printf("  component %d: chi %d, genus %d, boundary loops %d\n", c++,
                  s["euler_characteristic"].get<int>(), s["genus"].get<int>(),
                  s["boundary_loops"].get<int>());
    }
  }
  if (j.contains("cones")) {
    const auto& c = j["cones"];
    std::printf("cones file            %s\nread as               %s\n",
                c["file"].get<std::string>().c_str(), c["convention"].get<std::string>().c_str());
    std::printf("prescribed vertices   %d\ncones                 %d\n", c["prescribed"].get<int>(),
                c["count"].get<int>());
    if (c["free"].get<int>() > 0) {
      std::printf("free vertices         %d (listed 'free': angles chosen by param)\n",
                  c["free"].get<int>());
    }
    if (!c["min_angle"].is_null()) {
      std::printf("min cone angle        %.17g (%.6g pi)\nmax cone angle        %.17g (%.6g pi)\n",
                  c["min_angle"].get<double>(), c["min_angle"].get<double>() / M_PI,
                  c["max_angle"].get<double>(), c["max_angle"].get<double>() / M_PI);
    }
    for (const auto& f : c["first_cones"]) {
      std::printf("  vertex %-8d angle %s\n", f["vertex"].get<int>(),
                  io::angle_text(f["angle"].get<double>()).c_str());
    }
    if (c["gauss_bonnet_checked"].get<bool>()) {
      std::printf("gauss-bonnet residual %.3e\n", c["gauss_bonnet_residual"].get<double>());
    } else {
      std::printf("gauss-bonnet residual not checkable (free vertices)\n");
    }
    if (c["renormalized_by"].get<double>() > 0) {
      std::printf("renormalized by       %.3e\n", c["renormalized_by"].get<double>());
    }
    for (const auto& w : c["warnings"]) std::printf("warning: %s\n", w.get<std::string>().c_str());
  }
  for (const auto& w : j["warnings"]) std::printf("warning: %s\n", w.get<std::string>().c_str());
}

int run_info(const std::vector<std::string>& argv) {
  ArgSpec spec;
  spec.flags = {"--json", "--version", "--help", "-h", "--triangulate"};
  add_cone_options(&spec);
  Args args;
  std::string error;
  if (!parse_args(argv, spec, &args, &error)) return usage_error(error);
  if (args.has("--help") || args.has("-h")) {
    return std::printf("%s%s%s", kUsage, kConeOptionsHelp, kUsageTail), 0;
  }
  if (args.has("--version")) return print_version();
  if (args.positional.size() != 1) return usage_error("expected exactly one MESH argument");
  io::ConeReadOptions copt;
  if (std::string e = read_cone_options(args, &copt); !e.empty()) return usage_error(e);

  io::ReadOptions ropt;
  ropt.triangulate_polygons = args.has("--triangulate");
  auto lm = io::load_mesh(args.positional[0], ropt);
  if (!lm) return input_error(lm.error().message);
  nlohmann::json j = mesh_json(*lm);
  if (auto file = args.get("--cones")) {
    auto cones = io::read_cones(*file, lm->topology, copt);
    if (!cones) return input_error(cones.error().message);
    j["cones"] = cones_json(*file, *cones, lm->topology);
  }
  if (args.has("--json")) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    print_text(j);
  }
  return 0;
}

const RegisterCommand kRegister("info",
                                Command{"validate a mesh (and cones) and print its statistics",
                                        run_info});

}  // namespace
}  // namespace bdflat::cli
