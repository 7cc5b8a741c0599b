// `bdflat param MESH -o OUT.obj [...]`: bounded-distortion global parametrization with
// prescribed cones [CLW16 §6-§8] through pipeline::parametrize. Writes OUT.obj (original v,
// vt per cut-mesh vertex, f v/vt) only for a flat, verified result; a non-flat metric is laid
// out into OUT.not_flat.obj instead. stderr: how the cones were read, a legend and one line per
// iteration (unless --quiet), then one summary line; a failure is one line, and --report is
// written for it too (status "error"). Exit codes: 0 flat and verified, 1 not flat / failed
// stage / unreadable input, 2 usage error (one line, see usage.h), 128 + signal after SIGINT /
// SIGTERM (the run stops at its next safe point and writes what it reached, interrupt.h).
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "auto_cones_options.h"
#include "command.h"
#include "cone_options.h"
#include "interrupt.h"
#include "io/cones.h"
#include "io/metric_file.h"
#include "io/output_path.h"
#include "io/read_mesh.h"
#include "io/uv_obj.h"
#include "kernels/memory_info.h"
#include "layout/uv_normalize.h"
#include "output_check.h"
#include "pipeline/auto_cones.h"
#include "pipeline/cone_pruning.h"
#include "pipeline/face_bounds_file.h"
#include "pipeline/pipeline.h"
#include "pipeline/report_json.h"
#include "usage.h"

namespace bdflat::cli {
namespace {

constexpr const char* kUsage =
    "usage: bdflat param MESH -o OUT.obj [options]        (every option: --help-all)\n"
    "  Bounded-distortion parametrization with prescribed cones [CLW16]. MESH: .obj .off .ply\n"
    "Inputs\n"
    "  --cones FILE          target angles: Th_hat (one per vertex) or '<vertex> <angle>' lines\n"
    "                        (radians, 0-based). Without: interior flat, boundary free\n"
    "  --cones-one-based  --cones-curvature  --cones-renormalize  --cones-format auto|th_hat|\n"
    "                        sparse  --cones-tolerance X: how the file is read (--help-all)\n"
    "  --auto-cones          place cones automatically (added to --cones): --cone-sigma X,\n"
    "                        --max-cones N, --cone-quantum Q (--help-all)\n"

    "Outputs\n"
    "  -o OUT.obj            UVs (mesh units), written only when flat, else OUT.not_flat.obj\n"
    "  --uv-normalize        fit the UVs into [0,1]^2 instead, aspect ratio kept\n"
    "  --report R.json       JSON report: summary, settings, per-iteration log, distortion\n"
    "  --save-metric FILE    final squared edge lengths, also when not flat (--initial-metric)\n"
    "  --quiet               only warnings and the final summary line on stderr\n"
    "Variant and bounds\n"
    "  --variant V           energy and built-in bounds [CLW16 §8.1], default v1:\n"
    "                        v1 min max tau (no built-in bounds)\n"
    "                        v2 area-weighted sigma_a^2 + 1/sigma_b^2 (sigma <= 20, K <= 20)\n"
    "                        v3 Green-Lagrange (as v2)   v4 min max |eta| (sigma_b >= 1)\n"
    "                        v5 closest to --reference UV.obj or MESH's vt (sigma <= 3.5)\n"
    "  --max-sigma X         sigma_a <= X on every face (the tighter of this and the variant's)\n"
    "  --min-sigma X         sigma_b >= X on every face\n"
    "  --max-k X             conformal distortion sigma_a/sigma_b <= X (X > 1)\n"
    "  --bounds-per-face F   lines '<face> <max_sigma|-> <min_sigma|-> <max_k|->' (0-based)\n"
    "Limits\n"
    "  --time-limit S        wall-clock limit in seconds (default: none)\n"
    "  --max-iterations N    SCP iterations (default 500)\n"
    "  --threads N           threads (default: all CPUs; the output is identical for any N)\n"
    "Exit code: 0 flat and verified, 1 not flat or failed, 2 usage error, 130/143 interrupted.\n";

// The SCP internals; defaults are echoed in the report's "settings".
constexpr const char* kExpertUsage =
    "Expert options (SCP internals; the report's \"settings\" echoes every value used)\n"
    "  --initial-metric FILE start from a --save-metric file of the same mesh (inside the\n"
    "                        bounds) instead of the input's lengths\n"
    "  --reference UV.obj    v5: the reference map (its vt); default: MESH's own vt\n"
    "  --triangulate         fan-triangulate polygon faces (v0 v_k v_k+1, with a warning); the\n"
    "                        output has those triangles (default: a polygon is an error)\n"
    "  --curvature-equality  linearized curvature as an equality (Eq. 12), not the soft term\n"
    "                        (old name --hard-curvature); its rows are dense in the solver:\n"
    "                        meshes of a few thousand faces (refused past 4 GB of them)\n"
    "  --no-cetm             no CETM (conformal) finisher [§8.2]\n"
    "  --no-least-change     no least-change flattening (Gauss-Newton to the nearest flat\n"
    "                        metric in relative edge change) before each SCP step\n"
    "  --least-change-max-energy-growth X  keep its flat metric only if its energy <= X\n"
    "                        times the SCP iterate's (default 1.01)\n"
    "  --cetm-below DEG      try CETM once the curvature error < DEG degrees (default 1)\n"
    "  --cetm-max-energy-growth X  keep a flat CETM metric only if its energy <= X times the\n"
    "                        SCP iterate's (default 1.05)\n"
    "  --no-cetm-fallback    never return a flat CETM metric rejected only for its energy\n"
    "  --no-flat-descent     a run that is not flat returns the fallback as it is (default:\n"
    "                        the lowest-energy flat metric at hand, the fallback or CETM of\n"
    "                        the input, lowered by descent steps along flat metrics)\n"
    "  --polish              a flat run also takes those descent steps from its result:\n"
    "                        lower max sqrt(tau) (41 shared models: median -0.15%, up to\n"
    "                        -10.8%, never higher) at a median 1.7x the time\n"
    "  --min-change-below DEG  minimal-change SCP steps once the error < DEG degrees and CETM\n"
    "                        was rejected (default 1; 0: off)  (old --endgame-threshold)\n"
    "  --min-change-curvature-weight X  weight of their curvature residual (default 1e3)\n"
    "  --stall-steps K       stop after K steps in a row that each lower the error by less\n"
    "                        than --stall-fraction F (defaults 3, 0.01; K = 0: off)\n"
    "  --proximal-weight W   weight of the proximal term 1/2 W E(e_l) sum_e ((e - e_l)/e_l)^2\n"
    "                        in each SCP subproblem (default 3e-4; 0: the [CLW16] subproblem)\n"
    "  --subproblem-tol X    loosest IPM tolerance of an SCP step (default 1e-4; 1e-8: exact)\n"
    "  --subproblem-tol-factor F  step l uses clamp(F * error, 1e-8, X) (default 1e-4)\n"
    "  --subproblem-max-iter N    IPM iteration cap per SCP step (default: none)\n"
    "  --ipm-warm-start W    start each SCP step's IPM at W x the previous step's solution +\n"
    "                        (1 - W) x the cold start (0 <= W < 1; default 0: cold)\n"
    "  --dump-socp PREFIX    write SCP subproblem l as PREFIX<l>.cbf (replay: bdflat socp)\n";

constexpr const char* kCommand = "param";

int usage_error(const std::string& msg) { return cli::usage_error(kCommand, msg); }

int fail(const std::string& msg) { return failure(kCommand, msg); }

std::string not_flat_name(const std::string& out) {
  const std::string ext = ".obj";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0) {
    return out.substr(0, out.size() - ext.size()) + ".not_flat.obj";
  }
  return out + ".not_flat.obj";
}

// Settings messages name the C++ fields (scp.endgame_stall_fraction); the user typed options.
std::string param_words(const std::string& msg) {
  static const std::initializer_list<OptionName> kNames = {
      {"scp.max_iterations", "--max-iterations"},
      {"scp.time_limit_s", "--time-limit"},
      {"scp.cetm_threshold must", "--cetm-below must"},
      {"scp.subproblem_tol_max", "--subproblem-tol"},
      {"scp.subproblem_tol_factor", "--subproblem-tol-factor"},
      {"scp.subproblem_max_iter", "--subproblem-max-iter"},
      {"scp.ipm_warm_start", "--ipm-warm-start"},
      {"scp.cetm_max_energy_growth", "--cetm-max-energy-growth"},
      {"scp.least_change_max_energy_growth", "--least-change-max-energy-growth"},
      {"scp.endgame_threshold", "--min-change-below"},
      {"scp.endgame_stall_steps", "--stall-steps"},
      {"scp.endgame_stall_fraction", "--stall-fraction"},
      {"BuilderSettings.proximal_weight", "--proximal-weight"},
      {"num_threads", "--threads"},
      {"bounds: max sigma_a^2", "--max-sigma"},
      {"bounds: min sigma_b^2", "--min-sigma"},
      {"bounds: empty bound set: min sigma_b^2", "empty bounds: --min-sigma squared"},
  };
  return option_words(msg, kNames);
}

// Fills the numeric and bound settings from the flags; returns "" or the usage error.
std::string read_settings(const Args& a, pipeline::Settings* s) {
  std::string err;
  if (auto v = a.get("--variant")) {
    auto var = variants::parse_variant(*v);
    if (!var) return "--variant must be v1, v2, v3, v4 or v5 (got '" + *v + "')";
    s->scp.builder.variant = *var;
  }
  using pipeline::BoundKind;
  auto bound = [&](const char* name, double* target, BoundKind kind) -> bool {
    auto x = a.get_double(name, &err);
    if (!err.empty()) return false;
    if (!x) return true;
    auto sq = pipeline::squared_bound(*x, kind, name, *a.get(name));  // the settings hold squares
    if (!sq) {
      err = sq.error().message;
      return false;
    }
    *target = *sq;
    return true;
  };
  if (!bound("--max-sigma", &s->bounds.global.max_sigma_a_sq, BoundKind::kMaxSigma) ||
      !bound("--min-sigma", &s->bounds.global.min_sigma_b_sq, BoundKind::kMinSigma) ||
      !bound("--max-k", &s->bounds.global.max_k_sq, BoundKind::kMaxK)) {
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
  if (auto x = a.get_double("--cetm-below", &err)) {
    s->scp.cetm_threshold = *x * std::acos(-1.0) / 180.0;
  }
  if (auto x = a.get_double("--min-change-below", &err)) {
    s->scp.endgame_threshold = *x * std::acos(-1.0) / 180.0;
  }
  if (auto x = a.get_double("--min-change-curvature-weight", &err)) {
    if (!(*x > 0)) return "--min-change-curvature-weight must be > 0";
    s->scp.builder.min_change_lambda = *x;
  }
  if (auto x = a.get_double("--cetm-max-energy-growth", &err)) s->scp.cetm_max_energy_growth = *x;
  if (auto x = a.get_double("--proximal-weight", &err)) s->scp.builder.proximal_weight = *x;
  if (auto x = a.get_double("--ipm-warm-start", &err)) s->scp.ipm_warm_start = *x;
  if (auto x = a.get_double("--least-change-max-energy-growth", &err)) {
    s->scp.least_change_max_energy_growth = *x;
  }
  if (auto n = a.get_int("--stall-steps", &err)) {
    s->scp.endgame_stall_steps = static_cast<int32_t>(*n);
  }
  if (auto x = a.get_double("--stall-fraction", &err)) s->scp.endgame_stall_fraction = *x;
  if (!err.empty()) return err;
  s->scp.use_cetm = !a.has("--no-cetm");
  s->scp.use_least_change = !a.has("--no-least-change");
  s->scp.cetm_fallback = !a.has("--no-cetm-fallback");
  s->scp.flat_descent = !a.has("--no-flat-descent");
  s->scp.polish = a.has("--polish");
  if (auto d = a.get("--dump-socp")) s->scp.dump_cbf_prefix = *d;
  s->scp.builder.hard_curvature = a.has("--curvature-equality");
  if (auto st = s->validate(); !st) return param_words(st.error().message);
  return "";
}

Status write_json(const std::string& path, const nlohmann::json& j) {
  return io::write_text_file(path, j.dump(2) + "\n", "report");
}

ArgSpec param_spec() {
  ArgSpec spec;
  spec.flags = {"--help",
                "-h",
                "--help-all",
                "--no-cetm",
                "--no-least-change",
                "--quiet",
                "--no-cetm-fallback",
                "--no-flat-descent",
                "--polish",
                "--uv-normalize",
                "--triangulate",
                "--curvature-equality"};
  spec.options = {"--variant",
                  "--reference",
                  "--max-sigma",
                  "--min-sigma",
                  "--max-k",
                  "--bounds-per-face",
                  "-o",
                  "--report",
                  "--save-metric",
                  "--save-cones",
                  "--initial-metric",
                  "--threads",
                  "--max-iterations",
                  "--time-limit",
                  "--dump-socp",
                  "--subproblem-tol",
                  "--subproblem-tol-factor",
                  "--subproblem-max-iter",
                  "--cetm-below",
                  "--min-change-below",
                  "--min-change-curvature-weight",
                  "--ipm-warm-start",
                  "--proximal-weight",
                  "--least-change-max-energy-growth",
                  "--cetm-max-energy-growth",
                  "--stall-steps",
                  "--stall-fraction"};
  spec.aliases = {{"--hard-curvature", "--curvature-equality"},
                  {"--cetm-threshold", "--cetm-below"},
                  {"--endgame-threshold", "--min-change-below"},
                  {"--endgame-lambda", "--min-change-curvature-weight"},
                  {"--endgame-stall-steps", "--stall-steps"},
                  {"--endgame-stall-fraction", "--stall-fraction"}};
  add_cone_options(&spec);
  add_auto_cone_options(&spec);  // --auto-cones --cone-sigma --max-cones --cone-quantum
  add_cone_angle_option(&spec);
  return spec;
}

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// The CETM row's outcome in words: what the Newton finisher reached and what became of it
// (cetm_attempt.cpp notes "<reason>: rejected..." when it rejects a metric).
std::string cetm_words(const scp::IterationRecord& r, double flat_tol) {
  if (r.step > 0) return "flat, accepted";
  if (!r.cetm_error.empty()) return "failed: " + r.cetm_error;
  if (r.notes.empty()) {
    return std::string("no valid flat metric (Newton: ") + cetm::to_string(r.cetm_status) + ")";
  }
  std::string reason = r.notes.front();
  if (reason.find("rejected") == std::string::npos) return reason;  // e.g. the conformal start
  if (auto at = reason.find(": rejected"); at != std::string::npos) reason.erase(at, 10);
  return std::string(r.curvature_error <= flat_tol ? "flat" : "not flat") +
         " but rejected: " + reason;
}

void print_legend() {
  std::fputs(
      "progress, one line per iteration: kind (scp: a [CLW16] step; min-change: a minimal-\n"
      "  change step; flatten: least-change flattening; cetm: the conformal finisher;\n"
      "  descent: a step along flat metrics after a run that was not flat), SCP\n"
      "  iteration, error = max |K - K0| over the vertices in degrees, energy of the variant,\n"
      "  weight of the curvature term, step = the fraction of the step taken (0: none), ipm =\n"
      "  interior-point iterations (newton: Newton steps), status (tol: its tolerance), seconds\n",
      stderr);
}

void print_row(const scp::IterationRecord& r, double flat_tol) {
  if (r.kind == scp::Finisher::kCetmFallback) {
    std::fprintf(stderr, "fallback   %4d  error %.3e deg  energy %.6g  %s  %.2fs\n", r.iteration,
                 r.curvature_error * kDeg, r.energy, r.status_text().c_str(), r.seconds);
  } else if (r.kind == scp::Finisher::kLeastChange) {
    std::fprintf(stderr, "flatten    %4d  error %.3e deg  energy %.6g  newton %d: %s  %.2fs\n",
                 r.iteration, r.curvature_error * kDeg, r.energy, r.ipm_iterations,
                 r.step > 0.0 ? "accepted" : r.status_text().c_str(), r.seconds);
  } else if (r.kind == scp::Finisher::kCetm) {
    std::fprintf(stderr, "cetm       %4d  error %.3e deg  energy %.6g  newton %d: %s  %.2fs\n",
                 r.iteration, r.curvature_error * kDeg, r.energy, r.ipm_iterations,
                 cetm_words(r, flat_tol).c_str(), r.seconds);
  } else {
    std::fprintf(stderr,
                 "%s %4d  error %.3e deg  energy %.6g  weight %.3g  step %.4g  ipm %d %s (tol "
                 "%.0e)  %.2fs\n",
                 r.kind == scp::Finisher::kEndgame       ? "min-change"
                 : r.kind == scp::Finisher::kFlatDescent ? "descent   "
                                                         : "scp       ",
                 r.iteration, r.curvature_error * kDeg, r.energy, r.lambda, r.step,
                 r.ipm_iterations, r.status_text().c_str(), r.ipm_tol, r.seconds);
  }
}

// "cones: FILE: <convention>" and the first few cones with the file line each came from, so a
// wrong index base or value kind shows before the run (issue 16: kitten cones one vertex off).
void print_cones(const std::string& path, const io::ConeTargets& c, const mesh::Topology& topo) {
  std::fprintf(stderr, "cones: %s: %s; %d prescribed vertices, %d cones", path.c_str(),
               io::describe_convention(c).c_str(), c.num_prescribed, c.num_cones);
  if (c.num_free > 0) std::fprintf(stderr, ", %d free (angles chosen by the run)", c.num_free);
  std::fputc('\n', stderr);
  const std::vector<mesh::Index> first = io::first_cones(c, topo, 5);
  for (mesh::Index v : first) {
    const auto sv = static_cast<size_t>(v);
    const size_t line = sv < c.source_line.size() ? c.source_line[sv] : 0;
    std::string where = line > 0 ? " (line " + std::to_string(line) + ")" : "";
    std::fprintf(stderr, "  vertex %d%s: angle %s\n", v, where.c_str(),
                 io::angle_text(c.theta_hat[sv]).c_str());
  }
  if (c.num_cones > static_cast<mesh::Index>(first.size())) {
    std::fprintf(stderr, "  ... (%d more; the report's \"targets\" lists all)\n",
                 c.num_cones - static_cast<mesh::Index>(first.size()));
  }
}

// One run of `bdflat param` after the command line was read.
class ParamRun {
 public:
  ParamRun(const Args& a, pipeline::Settings s, AutoConeOptions auto_cones)
      : a_(a), s_(std::move(s)), auto_cones_(auto_cones) {
    inputs_.mesh_path = a.positional[0];
    inputs_.cones_path = a.get("--cones").value_or("");
    quiet_ = a.has("--quiet");
  }

  // Out of memory anywhere in the run (ours, CHOLMOD's or MUMPS's allocator: std::bad_alloc)
  // is an error with its report, like bad input; no output is written.
  int run(const io::ConeReadOptions& cone_options) {
    try {
      return run_guarded(cone_options);
    } catch (const std::bad_alloc&) {
      return input_error(kernels::out_of_memory_message());
    }
  }

 private:
  int run_guarded(const io::ConeReadOptions& cone_options) {
    // Before the run: a result that cannot be saved is found out now, not after the solve.
    // --save-metric may replace --initial-metric (read whole below, before any output).
    if (std::string e =
            clashing_output(a_, {"-o", "--report", "--save-metric", "--save-cones"},
                            {"--cones", "--reference", "--bounds-per-face", "--initial-metric"},
                            {{"--save-metric", "--initial-metric"}});
        !e.empty()) {
      return fail(e);  // no error report either: its path may be the one that clashes
    }
    if (std::string e = unwritable_output(a_, {"-o", "--report", "--save-metric", "--save-cones"});
        !e.empty()) {
      return input_error(e);
    }
    io::ReadOptions read_options;
    read_options.triangulate_polygons = a_.has("--triangulate");
    auto loaded = io::load_mesh(inputs_.mesh_path, read_options);
    if (!loaded) {
      const std::string& m = loaded.error().message;
      const bool polygon = loaded.error().code == ErrorCode::kPolygonFace;
      return input_error(polygon ? m + " (--triangulate fans polygons into triangles)" : m);
    }
    for (const auto& w : loaded->mesh.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const mesh::Topology& topo = loaded->topology;
    std::vector<double> theta;
    if (!inputs_.cones_path.empty()) {
      io::ConeReadOptions cone_read = cone_options;
      // The placed cones complete Gauss-Bonnet; the given ones alone need not satisfy it.
      cone_read.check_gauss_bonnet = !auto_cones_.enabled;
      auto c = io::read_cones(inputs_.cones_path, topo, cone_read);
      if (!c) return input_error(c.error().message);
      inputs_.cones_convention = io::describe_convention(*c);
      inputs_.cone_warnings = c->warnings;
      if (!quiet_) print_cones(inputs_.cones_path, *c, topo);
      for (const auto& w : c->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
      theta = std::move(c->theta_hat);
    } else if (auto_cones_.enabled) {
      theta = io::flat_interior_targets(topo);
    } else {
      auto t = io::flat_targets(topo);
      if (!t) return input_error(t.error().message);
      theta = std::move(*t);
    }
    if (auto_cones_.enabled) {
      inputs_theta_ = theta;
      auto placed = pipeline::place_auto_cones(loaded->mesh, topo, theta, auto_cones_.settings,
                                               auto_cones_.optimize_angles);
      if (!placed) return input_error(mesh_prefixed(placed.error()));
      placed_ = std::move(*placed);
      theta = placed_.theta_hat;
      if (!quiet_) {
        std::fprintf(stderr, "auto-cones: %zu cones placed (%s), angles %s\n", placed_.cones.size(),
                     placed_.report.value("stop_reason", std::string("?")).c_str(),
                     placed_.report.value("angles", std::string("?")).c_str());
      }
    }
    if (auto path = a_.get("--bounds-per-face")) {
      auto fb = pipeline::read_face_bounds(*path, topo.num_faces);
      if (!fb) return input_error(fb.error().message);
      s_.bounds.per_face = std::move(*fb);
    }
    if (auto path = a_.get("--initial-metric")) {
      auto m = io::read_metric(*path, topo);
      if (!m) return input_error(m.error().message);
      s_.scp.initial_metric = std::move(*m);
    }
    if (auto ref = a_.get("--reference")) {
      auto rm = io::read_mesh(*ref);
      if (!rm) return input_error(rm.error().message);
      if (rm->faces != loaded->mesh.faces || rm->face_uvs.size() != rm->faces.size()) {
        return input_error(*ref + ": reference must have the input's faces, each with vt indices");
      }
      s_.reference_uvs = rm->uvs;
      s_.reference_face_uvs = rm->face_uvs;
    }
    if (!quiet_) {
      std::fprintf(stderr, "%s: %d vertices, %d faces, genus %d, %zu boundary loops; variant %s\n",
                   inputs_.mesh_path.c_str(), topo.num_vertices, topo.num_faces, topo.genus(),
                   topo.boundary_loops.size(), variants::to_string(s_.scp.builder.variant));
      print_legend();
    }
    const double flat_tol = s_.scp.flat_tol_abs;
    auto progress = [this, flat_tol, second_run = false](const scp::IterationRecord& r) mutable {
      if (quiet_) return;
      if (r.tightest_bound_run && !second_run) {
        second_run = true;
        std::fputs(
            "tightest bound: the bounds stopped the run; the same cones under V1 without "
            "bounds, to name the bound that can be met:\n",
            stderr);
      }
      print_row(r, flat_tol);
    };
    // Ctrl-C / SIGTERM: stop at the next IPM iteration or SCP step and keep what was reached.
    const InterruptScope signals;
    s_.scp.should_stop = [] { return interrupted(); };
    if (auto_cones_.prune) {
      auto note = [this](const std::string& line) {
        if (!quiet_) std::fprintf(stderr, "%s\n", line.c_str());
      };
      auto pruned = pipeline::prune_auto_cones(loaded->mesh, topo, inputs_theta_,
                                               auto_cones_.settings, placed_, s_, progress, note);
      if (!pruned) return input_error(pruned.error().message);
      placed_ = std::move(pruned->placed);
      theta = placed_.theta_hat;
      pipeline::use_pruned_start(*pruned, &s_);
      if (!quiet_) {
        std::fprintf(stderr, "cone pruning: %s; the run with %zu cones:\n",
                     placed_.report["pruning"].value("stop", std::string("?")).c_str(),
                     placed_.cones.size());
      }
    }
    auto rep = pipeline::parametrize(loaded->mesh, topo, theta, s_, progress);
    if (!rep) return input_error(mesh_prefixed(rep.error()));
    return finish(*loaded, *rep);
  }

  // A pipeline error in words of the command line; one about the mesh (a sliver) names it.
  std::string mesh_prefixed(const Error& e) const {
    return mesh_error_message(inputs_.mesh_path, {e.code, param_words(e.message)});
  }

  // A failure before any result: the one-line message, and the report says "error".
  int input_error(const std::string& msg) {
    // The error report too is written only where an output may go (not over /dev/null).
    if (auto path = a_.get("--report"); path && io::check_output_path(*path)) {
      (void)write_json(*path, pipeline::error_report_json(msg, s_, inputs_));
    }
    return fail(msg);
  }

  int finish(const io::LoadedMesh& m, pipeline::Report& rep) {
    const mesh::Topology& topo = m.topology;
    const OutputScope writing;  // a second signal now waits for the outputs to be complete
    if (auto path = a_.get("--save-metric")) {
      if (auto w = io::write_metric(*path, topo, rep.scp.e); !w) return fail(w.error().message);
    }
    if (auto path = a_.get("--save-cones")) {  // the map's cones, optimized angles included
      const std::string text = io::sparse_cone_text(
          topo, rep.final_targets,
          {"bdflat param: " + inputs_.mesh_path + " (" + scp::to_string(rep.status) + ")",
           std::to_string(rep.num_cones) + " cones of the map"});
      if (auto w = io::write_text_file(*path, text, "cones"); !w) return fail(w.error().message);
    }
    const bool flat = rep.status == pipeline::Status::kFlat;
    const std::string out = *a_.get("-o");
    inputs_.output = flat ? out : not_flat_name(out);
    const bool normalize = a_.has("--uv-normalize");
    double uv_scale = 1.0;
    if (normalize) uv_scale = layout::normalize_uvs(&rep.layout.uvs);
    auto st = io::write_uv_obj(inputs_.output, m.mesh, rep.layout.uvs,
                               rep.cut.cut_mesh.face_cut_vertices);
    if (!st) return fail(st.error().message);
    if (auto path = a_.get("--report")) {
      nlohmann::json j = pipeline::report_json(rep, topo, inputs_);
      j["uv"] = {{"units", normalize ? "unit_square" : "mesh"}, {"scale", uv_scale}};
      if (auto_cones_.enabled) {
        j["cone_placement"] = pipeline::cone_report_with_final_angles(placed_, rep.final_targets);
      }
      if (interrupted()) {  // the hook's "stopped", named after what stopped it
        j["scp"]["stop_reason"] = "interrupted";
        j["summary"]["stop_reason"] = "interrupted";
        j["interrupted_by"] = interrupt_name();
      }
      if (auto w = write_json(*path, j); !w) return fail(w.error().message);
    }
    if (!flat && interrupted()) {
      (void)fail(std::string("interrupted (") + interrupt_name() + "): " + rep.message + " -> " +
                 inputs_.output);
      return interrupt_exit_code();
    }
    if (!flat) {
      return fail(std::string(scp::to_string(rep.status)) + ": " + rep.message + " -> " +
                  inputs_.output);
    }
    std::fprintf(stderr,
                 "bdflat param: flat after %d SCP iterations (finisher %s), %.2f s: max sqrt(tau) "
                 "%.6g, max k %.4g, %d flips -> %s\n",
                 rep.scp.iterations, scp::to_string(rep.scp.finisher), rep.timings.total_s,
                 rep.distortion.sqrt_tau.max, rep.distortion.k.max, rep.flips,
                 inputs_.output.c_str());
    return 0;
  }

  const Args& a_;
  pipeline::Settings s_;
  pipeline::RunInputs inputs_;
  AutoConeOptions auto_cones_;
  std::vector<double> inputs_theta_;  // the targets before the placement (cone pruning)
  pipeline::AutoConeOutcome placed_;  // --auto-cones: the placed cones and their report
  bool quiet_ = false;
};

int run_param(const std::vector<std::string>& argv) {
  Args a;
  std::string err;
  if (!parse_args(argv, param_spec(), &a, &err)) return usage_error(err);
  if (a.has("--help-all")) {
    std::printf("%sHow the cone file is read\n%sAutomatic cones\n%s%s%s", kUsage, kConeOptionsHelp,
                kAutoConeUsage, kConeAngleUsage, kExpertUsage);
    return 0;
  }
  if (a.has("--help") || a.has("-h")) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (a.positional.size() != 1) {
    return usage_error(a.positional.empty() ? "missing MESH"
                                            : "expected one MESH, got " +
                                                  std::to_string(a.positional.size()) + " files");
  }
  if (!a.get("-o")) return usage_error("-o OUT.obj is required");
  for (const char* flag : {"-o", "--report", "--save-metric", "--save-cones"}) {
    if (a.get(flag) && a.get(flag)->empty()) return usage_error(std::string(flag) + ": empty path");
  }
  io::ConeReadOptions cone_options;
  if (std::string e = read_cone_options(a, &cone_options); !e.empty()) return usage_error(e);
  pipeline::Settings s;
  if (std::string e = read_settings(a, &s); !e.empty()) return usage_error(e);
  AutoConeOptions auto_cones;
  if (std::string e = read_auto_cone_options(a, &auto_cones); !e.empty()) return usage_error(e);
  return ParamRun(a, std::move(s), auto_cones).run(cone_options);
}

const RegisterCommand kRegister("param",
                                Command{"bounded-distortion parametrization with cones",
                                        run_param});

}  // namespace
}  // namespace bdflat::cli
