// bdflat's public C++ API: bounded-distortion parametrization of a triangle mesh in the
// space of metrics [CLW16] on libigl-style Eigen matrices. One call,
//   bdflat::Result r = bdflat::parametrize(V, F, theta_hat, options);
// runs what `bdflat param` runs (same validation, same messages, same report): targets →
// SCP (+ CETM) → cut graph → layout → checks → statistics. No exception leaves this API:
// every failure is Result::status == Outcome::kError (or an Error of the readers) with the
// message the CLI prints. Public headers include only Eigen, the standard library and other
// public headers (bdflat/ipm.h and what it includes).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ipm/settings.h"
#include "kernels/expected.h"

namespace bdflat {

enum class Variant {
  kV1,  // min max_i τ_i, τ = max(σa², 1/σb²)  [CLW16 §8.1]
  kV2,  // Σ w_i β_i, β = σa² + 1/σb², with σa, 1/σb, K <= 20
  kV3,  // Σ w_i ‖M_i − I‖²_F, with σa, 1/σb, K <= 20
  kV4,  // min max_i |η_i|, σb >= 1
  kV5,  // closest to a reference map (Options::reference_uv / reference_fuv), σa, 1/σb <= 3.5
};
const char* to_string(Variant v) noexcept;  // "v1" ... "v5"

enum class Outcome {
  kFlat,     // flat metric, laid out, every check passed
  kNotFlat,  // stopped before flatness (iteration / time limit, stall, progress returned
             // false): the bounded-distortion metric reached is laid out
  kError,    // bad input or a failed stage; see Result::message
};
const char* to_string(Outcome s) noexcept;  // "flat", "not_flat", "error"

// One SCP iteration or CETM attempt, as the CLI prints it per line.
struct Iteration {
  int32_t iteration = 0;            // 1-based SCP iteration (CETM records carry the next number)
  std::string kind = "scp";         // the step: "scp" ([CLW16 §7.2] subproblem), "endgame"
                                    // (minimal-change), "cetm" (finisher [§8.2]), "least_change"
                                    // (Gauss-Newton finisher), "cetm_fallback"
  bool tightest_bound_run = false;  // a row of the V1 run without bounds made after the bounds
                                    // stopped the run, to name the tightest bound (progress
                                    // callback only; not in Result::history)
  double curvature_error = 0;       // ‖K − K0‖∞ after the step (radians)
  double energy = 0;                // E(e) of the variant after the step
  double lambda = 0;                // λ_l of the subproblem [CLW16 §7.2] (0 for CETM)
  double step = 0;                  // accepted step s (1, 1/2, ...; 0 if rejected)
  int32_t halvings = 0;             // backtracking halvings
  int32_t ipm_iterations = 0;       // IPM iterations (CETM: Newton iterations)
  double ipm_tol = 0;               // tolerance of the subproblem (0 for CETM)
  std::string ipm_status;           // "solved", "almost_solved", ... or the CETM status
  double seconds = 0;               // wall time of this iteration
};

// Called after every iteration, from the solving thread; return false to stop the run (it
// then ends kNotFlat with the bounded metric reached, like a time limit).
using ProgressCallback = std::function<bool(const Iteration&)>;

// Per-face bounds [CLW16 §6.2.3] on top of the variant's defaults and the global bounds
// (the tighter one wins). Each vector is empty (no bound) or has one entry per face;
// +inf (max_sigma, max_k) or 0 (min_sigma) = no bound on that face.
struct FaceBoundArrays {
  Eigen::VectorXd max_sigma;  // σa <= max_sigma[f]
  Eigen::VectorXd min_sigma;  // σb >= min_sigma[f]
  Eigen::VectorXd max_k;      // K = σa/σb <= max_k[f] (> 1)
};

// The SCP settings a user may want to change; unset = the CLI's default (scp::Settings).
struct ScpOptions {
  std::optional<double> subproblem_tol_max;     // loosest IPM tolerance (1e-8 = exact)
  std::optional<double> subproblem_tol_factor;  // tolerance per radian of curvature error
  std::optional<int32_t> subproblem_max_iter;   // IPM iteration cap per SCP step (0: ipm's)
  std::optional<double> ipm_warm_start;         // IPM warm-start weight in [0, 1) (0: cold)
  std::optional<bool> use_cetm;                 // CETM finisher [CLW16 §8.2]
  std::optional<bool> use_least_change;         // least-change flattening before each SCP step
  std::optional<double> least_change_max_energy_growth;  // accepted if E <= this × E(e_l)
  std::optional<double> cetm_threshold;                  // radians
  std::optional<bool> cetm_fallback;                     // keep a flat CETM metric rejected for E
  std::optional<bool> flat_descent;  // not flat: descend along flat metrics from the best one
  std::optional<bool> polish;        // flat: descend along flat metrics from the result too
  std::optional<double> cetm_max_energy_growth;  // CETM accepted if E <= this × E(e_l)
  std::optional<double> endgame_threshold;       // radians (0: no endgame)
  std::optional<int32_t> endgame_stall_steps;    // 0: no stall rule
  std::optional<double> endgame_stall_fraction;  // a step is slow below this decrease
  std::optional<double> proximal_weight;         // proximal term of each subproblem (0: off)
  std::optional<bool> hard_curvature;            // curvature rows as equalities
  std::string dump_cbf_prefix;                   // if set: subproblem l -> <prefix><l>.cbf
  Eigen::VectorXd initial_metric;                // warm start (squared lengths per edge of
                                                 // Result::edges' numbering); empty: e0
};

// Automatic cone placement before the run, as `bdflat param --auto-cones` (README "Automatic
// cones"): cones at the extremes of the conformal scale factor (greedy, added to the cones
// of theta_hat) until the conformal map's scale range e^((max u − min u)/2) <= cone_sigma or
// max_cones are placed; then the variant runs with the placed cones' angles free (the
// optimization chooses them, optimize_angles) or fixed at the placement's angles.
struct AutoConeOptions {
  bool enabled = false;
  double cone_sigma = 2.0;  // placement target (> 1)
  int32_t max_cones = 64;   // at most this many placed cones (>= 0)
  double quantum = 0;       // 0: exact angles; 2π/k: multiples of it (then fixed)
  // true: the placed cones' angles are free, chosen by the optimization; false: the
  // placement's angles. Unset: true without a quantum, false with one (quantized angles
  // cannot be optimized: true with a quantum is an error).
  std::optional<bool> optimize_angles;
  // Cone pruning (`param --cone-prune`, README "Automatic cones"): place twice the cones, run
  // with all their angles free, keep those whose angles end least flat, run again from that
  // metric, down to the placed count; better positions for the same count at three more runs.
  // Needs optimized angles. Result::report_json's "cone_placement"/"pruning" has the rounds.
  bool prune = false;

  [[nodiscard]] bool optimizes_angles() const { return optimize_angles.value_or(quantum == 0); }
};

struct Options {
  Variant variant = Variant::kV1;
  // Global bounds (unset = none beyond the variant's): σa <= max_sigma, σb >= min_sigma,
  // K <= max_k. The same checks as the CLI's --max-sigma, --min-sigma (> 0), --max-k (> 1).
  std::optional<double> max_sigma;
  std::optional<double> min_sigma;
  std::optional<double> max_k;
  FaceBoundArrays per_face;
  // V5 reference map: UV positions (#UV×2) and per face the UV index of each corner (#F×3).
  Eigen::MatrixXd reference_uv;
  Eigen::MatrixXi reference_fuv;
  int32_t threads = 0;          // threads (0 = all CPUs); results do not depend on it
  double time_limit_s = -1;     // wall-clock cap in seconds (<= 0: none)
  int32_t max_iterations = -1;  // SCP iteration cap (< 0: the default 500)
  ProgressCallback progress;    // optional, see ProgressCallback
  // Optional cancel hook, asked before each SCP iteration and once per IPM iteration (e.g. to
  // poll for Ctrl-C); true stops the run as a false from progress does.
  std::function<bool()> should_stop;
  AutoConeOptions auto_cones;  // cone placement first (off by default)
  ScpOptions scp;              // advanced SCP settings
  ipm::Settings ipm;           // advanced IPM settings of every subproblem (bdflat/ipm.h)

  // Ok, or the first bad field named (the CLI's wording for the flags it shares).
  [[nodiscard]] ::bdflat::Status validate() const;
};

// Area-weighted mean and max of a per-face measure.
struct Stat {
  double max = 0;
  double mean = 0;
};

struct Distortion {
  Stat sqrt_tau;     // √τ = max(σa, 1/σb)
  Stat sigma_a;      // σa
  Stat inv_sigma_b;  // 1/σb
  Stat k;            // small dilatation (σa − σb)/(σa + σb)
};

struct StageTimings {
  double scp_s = 0;     // SCP incl. CETM
  double cetm_s = 0;    // CETM part of scp_s
  double cut_s = 0;     // cut graph
  double layout_s = 0;  // layout and its checks
  double stats_s = 0;   // distortion statistics
  double total_s = 0;   // the whole parametrize() call
};

struct Result {
  Outcome status = Outcome::kError;
  std::string message;     // what happened, with the numbers (the CLI's message on error)
  bool bad_input = false;  // kError from the input checks (shapes, mesh, targets, options),
                           // before anything ran; false for a stage that failed
  // The layout in libigl's convention for a cut mesh: uv has one row per cut-mesh vertex,
  // fuv(f, k) is the uv row of corner k of face f (F's corner order).
  Eigen::MatrixXd uv;   // #UV × 2
  Eigen::MatrixXi fuv;  // #F × 3
  // The final metric: edges(i, :) = (v0, v1), v0 < v1, and its flat squared length.
  Eigen::MatrixXi edges;           // #E × 2
  Eigen::VectorXd edge_length_sq;  // #E
  // Per face, of the final metric against the input's [CLW16 Eq. 1-3].
  Eigen::VectorXd sigma_a, sigma_b, sqrt_tau, k;  // #F each; k = (σa − σb)/(σa + σb)
  Distortion distortion;                          // area-weighted statistics of the per-face values
  int32_t flips = 0;                              // flipped or degenerate UV triangles
  double worst_angle_error = 0;  // max |K(e) − K0| over constrained vertices (radians)
  int32_t num_constrained = 0;   // vertices with a curvature target
  int32_t num_cones = 0;         // cones of the map: constrained vertices whose target is not
                                 // flat, plus free interior vertices whose angle is not 2π
  // Per vertex the angle sum the map has at its cones: theta_hat with every free interior
  // vertex (NaN in theta_hat) given the final metric's angle sum; boundary free stays NaN.
  Eigen::VectorXd final_targets;
  // Options::auto_cones: the placed cones, each with the placement's angle and the map's.
  struct PlacedCone {
    int32_t vertex = -1;
    double placed_angle = 0;
    double final_angle = 0;
  };
  std::vector<PlacedCone> placed_cones;
  std::string cone_placement_stop;  // "target_reached", "max_cones", "no_candidates"
  int32_t scp_iterations = 0;
  int32_t ipm_iterations = 0;  // over all SCP steps
  std::string stop_reason;     // "flat", "max_iterations", "time_limit", "stopped", ...
  std::string finisher;        // which step produced the metric ("cetm", "scp", ...)
  std::vector<Iteration> history;
  StageTimings timings;
  std::string report_json;  // the JSON report `bdflat param --report` writes
};

// theta_hat: per vertex the target angle sum in radians, NaN = free; empty = every interior
// vertex flat (2π), boundary free, as `bdflat param` without --cones. A free interior vertex
// is a cone whose angle the optimization chooses (Result::final_targets; Gauss-Bonnet is
// then checked only on components without free vertices): `bdflat param --auto-cones` frees
// the placed cones this way. V: #V×3, F: #F×3
// 0-based, counter-clockwise. Thread-safe for distinct calls (no global state besides
// the pool of worker threads: a parallel loop that finds it in use by another call runs
// serially, with the same result).
[[nodiscard]] Result parametrize(const Eigen::MatrixXd& V,
                                 const Eigen::MatrixXi& F,
                                 const Eigen::VectorXd& theta_hat = Eigen::VectorXd(),
                                 const Options& options = Options());

// A mesh file's contents: V (#V×3), F (#F×3, 0-based), and for an OBJ with `vt` the UVs
// (TC, #TC×2) and per-corner UV indices (FTC, #F×3; both empty otherwise).
struct MeshData {
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  Eigen::MatrixXd TC;
  Eigen::MatrixXi FTC;
};
// OBJ / OFF / PLY (ASCII and binary) with the CLI's reader and its messages ("path:line:
// what"). The mesh is validated as `bdflat param` validates it (manifold, orientable,
// finite, non-degenerate).
[[nodiscard]] Expected<MeshData> read_mesh(const std::string& path);

struct ConeOptions {
  bool one_based = false;    // sparse `index angle` lists count vertices from 1
  bool curvature = false;    // values are curvatures K, not angle sums θ
  bool renormalize = false;  // spread a small Gauss-Bonnet residual over the cones
};
// A cone file (Th_hat: one angle per vertex; or sparse `index angle` lines) for the mesh
// (V, F): per vertex θ̂ (NaN = free). Gauss-Bonnet is checked (that needs the faces).
[[nodiscard]] Expected<Eigen::VectorXd> read_cones(const std::string& path,
                                                   const Eigen::MatrixXd& V,
                                                   const Eigen::MatrixXi& F,
                                                   const ConeOptions& options = ConeOptions());

// The CLI's UV OBJ: `v` of V, `vt` of uv, `f v/vt` (written to a temporary file and renamed,
// so a failure never leaves a partial file or destroys an existing one).
[[nodiscard]] ::bdflat::Status write_uv_obj(const std::string& path,
                                            const Eigen::MatrixXd& V,
                                            const Eigen::MatrixXi& F,
                                            const Eigen::MatrixXd& uv,
                                            const Eigen::MatrixXi& fuv);

// The library's version ("0.1.0").
const char* version() noexcept;

}  // namespace bdflat
