// `bdflat param MESH -o OUT.obj [...]`: bounded-distortion global parametrization with
// prescribed cones [CLW16 §6-§8] through pipeline::parametrize. Writes OUT.obj (original v,
// vt per cut-mesh vertex, f v/vt) only for a flat, verified result; a non-flat metric is laid
// out into OUT.not_flat.obj instead. Exit codes: 0 flat and verified, 1 not flat / failed
// stage / unreadable input, 2 usage error.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "auto_cones_options.h"
#include "command.h"
#include "io/cones.h"
#include "io/metric_file.h"
#include "io/read_mesh.h"
#include "io/uv_obj.h"
#include "pipeline/face_bounds_file.h"
#include "pipeline/pipeline.h"
#include "pipeline/report_json.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat param MESH -o OUT.obj [options]\n"
    "  Bounded-distortion parametrization with prescribed cones [CLW16].\n"
    "  --cones FILE          Th_hat (one target angle per vertex) or sparse '<vertex> <angle>'\n"
    "                        (radians). Without: every interior vertex flat, boundary free\n"
    "  --cones-one-based     sparse vertex indices start at 1\n"
    "  --cones-curvature     values are curvatures K instead of angles\n"
    "  --cones-renormalize   spread a small (print-rounding) Gauss-Bonnet residual over the cones\n"
    "  --variant v1|v2|v3|v4|v5  energy [§8.1] (default v1: min max tau)\n"
    "  --reference UV.obj    v5: reference map (its vt); default: the input's own vt\n"
    "  --max-sigma X         sigma_a <= X on every face   (tighter than the variant's wins)\n"
    "  --min-sigma X         sigma_b >= X on every face\n"
    "  --max-k X             K = sigma_a/sigma_b <= X on every face (X > 1)\n"
    "  --bounds-per-face F   lines '<face> <max_sigma|-> <min_sigma|-> <max_k|->' (0-based)\n"
    "  --hard-curvature      linearized curvature as equality (Eq. 12) instead of the soft term\n"
    "  -o OUT.obj            output (written only when flat; else OUT.not_flat.obj)\n"
    "  --report R.json       JSON report (settings, per-iteration log, distortion, timings)\n"
    "  --save-metric FILE    write the final squared edge lengths ('v0 v1 l2' per edge), also\n"
    "                        when not flat (to resume with --initial-metric)\n"
    "  --initial-metric FILE start SCP from this metric (a --save-metric file of the same mesh,\n"
    "                        inside the variant's bounds) instead of the input's lengths\n"
    "  --threads N           OpenMP threads (results are identical for any N)\n"
    "  --max-iterations N    SCP iterations (default 500)\n"
    "  --time-limit S        wall-clock limit in seconds\n"
    "  --no-cetm             no CETM finisher [§8.2]\n"
    "  --trust-region        trust region on e/e_l once SCP steps get small (scp::Settings)\n"
    "  --quiet               no per-iteration progress on stderr\n"
    "  --dump-socp PREFIX    write SCP subproblem l as PREFIX<l>.cbf (for solver replay)\n"
    "  --subproblem-tol X    loosest IPM gap/feasibility tolerance of an SCP step (default 1e-4;\n"
    "                        step l uses clamp(F * |K-K0|, 1e-8, X); 1e-8 = exact solves)\n"
    "  --subproblem-tol-factor F  (default 1e-4)\n"
    "  --subproblem-max-iter N    IPM iteration cap per SCP step (default: none)\n"
    "  --cetm-threshold DEG  CETM once |K-K0| < DEG degrees (default 1) [§8.2]\n"
    "  --endgame-threshold DEG  minimal-change SCP steps once |K-K0| < DEG degrees and CETM\n"
    "                        was rejected (default 1; 0: off)\n"
    "  --endgame-lambda X    weight of the curvature residual in endgame steps (default 1e3)\n"
    "  --endgame-stall-steps K  stop the endgame after K steps in a row that each lower the\n"
    "                        error by less than --endgame-stall-fraction (default 3; 0: off)\n"
    "  --endgame-stall-fraction F  (default 0.01)\n"
    "  --cetm-max-energy-growth X  accept a flat CETM metric only if E <= X * E(e_l) (default 4)\n"
    "  --no-cetm-fallback    do not return a flat CETM metric rejected only for its energy\n"
    "                        when the run ends not flat (report: scp.finisher cetm_fallback)\n"
    "  Exit code: 0 flat and verified, 1 not flat or failed, 2 usage error.\n";

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "bdflat param: %s\n%s", msg.c_str(), kUsage);
  return 2;
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "bdflat param: %s\n", msg.c_str());
  return 1;
}

std::string not_flat_name(const std::string& out) {
  const std::string ext = ".obj";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
    return out.substr(0, out.size() - ext.size()) + ".not_flat.obj";
  }
  return out + ".not_flat.obj";
}

// Fills the numeric and bound settings from the flags; returns "" or the usage error.
std::string read_settings(const Args& a, pipeline::Settings* s) {
  std::string err;
  if (auto v = a.get("--variant")) {
    auto var = variants::parse_variant(*v);
    if (!var) return "--variant must be v1, v2, v3, v4 or v5 (got '" + *v + "')";
    s->scp.builder.variant = *var;
  }
  auto bound = [&](const char* name, double* target, bool k) -> bool {
    auto x = a.get_double(name, &err);
    if (!err.empty()) return false;
    if (!x) return true;
    if (!(*x > (k ? 1.0 : 0.0))) {
      err = std::string(name) + (k ? " must be > 1" : " must be > 0");
      return false;
    }
    *target = *x * *x;
    return true;
  };
  if (!bound("--max-sigma", &s->bounds.global.max_sigma_a_sq, false) ||
      !bound("--min-sigma", &s->bounds.global.min_sigma_b_sq, false) ||
      !bound("--max-k", &s->bounds.global.max_k_sq, true)) {
    return err;
  }
  if (auto n = a.get_int("--threads", &err)) s->num_threads = static_cast<int32_t>(*n);
  if (auto n = a.get_int("--max-iterations", &err))
    s->scp.max_iterations = static_cast<int32_t>(*n);
  if (auto t = a.get_double("--time-limit", &err)) s->scp.time_limit_s = *t;
  if (auto x = a.get_double("--subproblem-tol", &err)) s->scp.subproblem_tol_max = *x;
  if (auto x = a.get_double("--subproblem-tol-factor", &err)) s->scp.subproblem_tol_factor = *x;
  if (auto n = a.get_int("--subproblem-max-iter", &err))
    s->scp.subproblem_max_iter = static_cast<int32_t>(*n);
  if (auto x = a.get_double("--cetm-threshold", &err)) {
    s->scp.cetm_threshold = *x * std::acos(-1.0) / 180.0;
  }
  if (auto x = a.get_double("--endgame-threshold", &err)) {
    s->scp.endgame_threshold = *x * std::acos(-1.0) / 180.0;
  }
  if (auto x = a.get_double("--endgame-lambda", &err)) s->scp.builder.min_change_lambda = *x;
  if (auto x = a.get_double("--cetm-max-energy-growth", &err)) s->scp.cetm_max_energy_growth = *x;
  if (auto n = a.get_int("--endgame-stall-steps", &err)) {
    s->scp.endgame_stall_steps = static_cast<int32_t>(*n);
  }
  if (auto x = a.get_double("--endgame-stall-fraction", &err)) s->scp.endgame_stall_fraction = *x;
  if (!err.empty()) return err;
  s->scp.use_cetm = !a.has("--no-cetm");
  s->scp.cetm_fallback = !a.has("--no-cetm-fallback");
  s->scp.trust_region = a.has("--trust-region");
  if (auto d = a.get("--dump-socp")) s->scp.dump_cbf_prefix = *d;
  s->scp.builder.hard_curvature = a.has("--hard-curvature");
  if (auto st = s->validate(); !st) return st.error().message;
  return "";
}

// Per-vertex target angles: the cone file, or flat interior / free boundary.
Expected<std::vector<double>> read_targets(const Args& a, const io::LoadedMesh& m) {
  const mesh::Topology& topo = m.topology;
  if (auto path = a.get("--cones")) {
    io::ConeReadOptions opt;
    opt.one_based = a.has("--cones-one-based");
    opt.values_are_curvature = a.has("--cones-curvature");
    opt.renormalize = a.has("--cones-renormalize");
    if (a.has("--auto-cones")) opt.gauss_bonnet_tolerance = INFINITY;  // placed cones complete it
    auto c = io::read_cones(*path, topo, opt);
    if (!c) return c.error();
    return c->theta_hat;
  }
  const double pi = std::acos(-1.0);
  std::vector<double> theta(static_cast<size_t>(topo.num_vertices), 2 * pi);
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto vs = static_cast<size_t>(v);
    if (topo.vertex_on_boundary[vs] || !topo.vertex_referenced[vs]) {
      theta[vs] = std::numeric_limits<double>::quiet_NaN();
    }
  }
  if (a.has("--auto-cones")) return theta;  // the placed cones satisfy Gauss-Bonnet
  for (double r : io::gauss_bonnet_residuals(topo, theta)) {
    if (std::isfinite(r) && std::abs(r) > 1e-6) {
      return make_error(ErrorCode::kInvalidCones,
                        "no --cones given and a closed component is not a torus: a flat metric "
                        "needs cones (Gauss-Bonnet residual " +
                            std::to_string(r) + ")");
    }
  }
  return theta;
}

Status write_json(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return make_error(ErrorCode::kIo, path + ": cannot write report");
    f << j.dump(2) << "\n";
    if (!f) return make_error(ErrorCode::kIo, path + ": cannot write report");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    return make_error(ErrorCode::kIo, path + ": cannot rename the report into place");
  }
  return ok();
}

int run_param(const std::vector<std::string>& argv) {
  ArgSpec spec;
  spec.flags = {
      "--help",    "-h",      "--cones-one-based", "--cones-curvature", "--cones-renormalize",
      "--no-cetm", "--quiet", "--hard-curvature",  "--trust-region",    "--no-cetm-fallback"};
  spec.options = {"--cones",
                  "--variant",
                  "--reference",
                  "--max-sigma",
                  "--min-sigma",
                  "--max-k",
                  "--bounds-per-face",
                  "-o",
                  "--report",
                  "--save-metric",
                  "--initial-metric",
                  "--threads",
                  "--max-iterations",
                  "--time-limit",
                  "--dump-socp",
                  "--subproblem-tol",
                  "--subproblem-tol-factor",
                  "--subproblem-max-iter",
                  "--cetm-threshold",
                  "--endgame-threshold",
                  "--endgame-lambda",
                  "--cetm-max-energy-growth",
                  "--endgame-stall-steps",
                  "--endgame-stall-fraction"};
  add_auto_cone_options(&spec);  // --auto-cones --cone-sigma --max-cones --cone-quantum
  Args a;
  std::string err;
  if (!parse_args(argv, spec, &a, &err)) return usage_error(err);
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    std::fputs(kAutoConeUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 1) return usage_error("expected exactly one MESH");
  if (!a.get("-o")) return usage_error("-o OUT.obj is required");
  pipeline::Settings s;
  if (std::string e = read_settings(a, &s); !e.empty()) return usage_error(e);
  AutoConeOptions auto_cones;
  if (std::string e = read_auto_cone_options(a, &auto_cones); !e.empty()) return usage_error(e);
  const std::string out = *a.get("-o");

  auto loaded = io::load_mesh(a.positional[0]);
  if (!loaded) return fail(loaded.error().message);
  const mesh::Topology& topo = loaded->topology;
  auto theta = read_targets(a, *loaded);
  if (!theta) return fail(theta.error().message);
  nlohmann::json cone_report;  // --auto-cones: cones added to the targets
  if (auto_cones.enabled) {
    auto placed = place_auto_cones(loaded->mesh, topo, *theta, auto_cones.settings);
    if (!placed) return fail(placed.error().message);
    *theta = std::move(placed->theta_hat);
    cone_report = std::move(placed->report);
  }
  if (auto path = a.get("--bounds-per-face")) {
    auto fb = pipeline::read_face_bounds(*path, topo.num_faces);
    if (!fb) return fail(fb.error().message);
    s.bounds.per_face = std::move(*fb);
  }
  if (auto path = a.get("--initial-metric")) {
    auto m = io::read_metric(*path, topo);
    if (!m) return fail(m.error().message);
    s.scp.initial_metric = std::move(*m);
  }
  if (auto ref = a.get("--reference")) {
    auto rm = io::read_mesh(*ref);
    if (!rm) return fail(rm.error().message);
    if (rm->faces != loaded->mesh.faces || rm->face_uvs.size() != rm->faces.size()) {
      return fail(*ref + ": reference must have the input's faces, each with vt indices");
    }
    s.reference_uvs = rm->uvs;
    s.reference_face_uvs = rm->face_uvs;
  }
  const bool quiet = a.has("--quiet");
  auto progress = [quiet](const scp::IterationRecord& r) {
    if (quiet) return;
    std::fprintf(stderr,
                 "%s %4d  |K-K0| %.3e  E %.6g  lambda %.3g  step %.4g  ipm %d %s (tol %.0e)  "
                 "%.2fs\n",
                 r.fallback ? "fallback"
                 : r.cetm   ? "cetm"
                            : (r.endgame ? "end " : "scp "),
                 r.iteration, r.curvature_error, r.energy, r.lambda, r.step, r.ipm_iterations,
                 r.ipm_status.c_str(), r.ipm_tol, r.seconds);
  };
  auto rep = pipeline::parametrize(loaded->mesh, topo, *theta, s, progress);
  if (!rep) return fail(rep.error().message);
  if (auto path = a.get("--save-metric")) {
    if (auto w = io::write_metric(*path, topo, rep->scp.e); !w) return fail(w.error().message);
  }
  const bool flat = rep->status == pipeline::Status::kFlat;
  const std::string target = flat ? out : not_flat_name(out);
  auto st =
      io::write_uv_obj(target, loaded->mesh, rep->layout.uvs, rep->cut.cut_mesh.face_cut_vertices);
  if (!st) return fail(st.error().message);
  if (auto path = a.get("--report")) {
    nlohmann::json j = pipeline::report_json(*rep);
    j["input"] = {{"mesh", a.positional[0]},       {"cones", a.get("--cones").value_or("")},
                  {"vertices", topo.num_vertices}, {"faces", topo.num_faces},
                  {"edges", topo.num_edges},       {"components", topo.num_components},
                  {"genus", topo.genus()},         {"boundary_loops", topo.boundary_loops.size()}};
    j["output"] = target;
    if (auto_cones.enabled) j["cone_placement"] = cone_report;
    // The targets actually used (after any renormalization), non-2π ones only, as
    // [vertex, angle] pairs: what verify_uv.py --cones needs.
    nlohmann::json targets = nlohmann::json::array();
    const double two_pi = 2 * std::acos(-1.0);
    for (size_t v = 0; v < theta->size(); ++v) {
      const double t = (*theta)[v];
      if (!std::isnan(t) && std::abs(t - two_pi) > 1e-12) targets.push_back({v, t});
    }
    j["targets"] = std::move(targets);
    if (auto w = write_json(*path, j); !w) return fail(w.error().message);
  }
  if (!flat) {
    return fail(std::string(scp::to_string(rep->status)) + ": " + rep->message + " -> " + target);
  }
  if (!quiet) {
    std::fprintf(stderr, "bdflat param: flat: %s -> %s (max sqrt(tau) %.6g)\n",
                 rep->message.c_str(), target.c_str(), rep->distortion.sqrt_tau.max);
  }
  return 0;
}

const RegisterCommand kRegister("param",
                                Command{"bounded-distortion parametrization with cones",
                                        run_param});

}  // namespace
}  // namespace bdflat::cli
