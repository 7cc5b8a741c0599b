// parametrize(): the bdflat product [CLW16 §6-§8] as stage orchestration only:
//   targets → SCP (+ CETM) [§7, §8.2] → cut graph through the cones → layout [§4.1] →
//   checks → distortion statistics.
// Components: the whole mesh is one SOCP (the subproblem separates over components except
// the shared scalars t, y, u, so V1 minimizes the max over ALL components and λ is global);
// cut graph and layout treat every component on its own.
// Honest failure: a non-flat metric is still laid out (status kNotFlat), never as success.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "kernels/expected.h"
#include "layout/cut_graph.h"
#include "layout/layout.h"
#include "layout/lscm_layout.h"
#include "mesh/mesh.h"
#include "pipeline/tightest_bound.h"
#include "scp/scp.h"
#include "variants/variant.h"

namespace bdflat::pipeline {

// The outcomes of the SCP stage, with stricter meaning here: kFlat = flat metric, laid out,
// every check passed; kNotFlat = SCP stopped before flatness (the bounded-distortion
// metric reached is laid out); kError = a stage failed (solver failure, or a flat metric
// whose layout fails a check). to_string: "flat", "not_flat", "error".
using Status = scp::Status;

struct Settings {
  scp::Settings scp;           // SCP / variant / IPM / CETM settings
  variants::BoundSpec bounds;  // user bounds on top of the variant's defaults (tighter wins)
  layout::CutSettings cut;     // cut graph
  // Layout and its checks, squared lengths reproduced to 1e-5 relative. The position-based
  // placement accumulated 1.7e-6 on penner-closed-myles/block (slivers); the rotation-based
  // one reaches 2.5e-10 there and <= 1.3e-11 on the other models <= 5k faces of the data,
  // so this could be tightened once the larger models are measured.
  layout::Settings layout{.tol_length_rel = 1e-5};
  std::vector<mesh::Vec2> reference_uvs;      // V5: reference map UVs (e.g. the input `vt`)
  std::vector<mesh::Tri> reference_face_uvs;  // V5: per face the UV index of each corner
  int32_t num_threads = 0;                    // threads (0 = all CPUs); results do not depend on it
  // A run stopped by its bounds (no step inside them lowers the curvature error) then runs V1
  // without bounds on the same mesh and cones, within the time left, to name the tightest
  // bound that can be met (Report::tightest_bound, tightest_bound.h).
  bool suggest_tightest_bound = true;

  [[nodiscard]] bdflat::Status validate() const;
};

// Area-weighted (3D area) mean and max of a per-face distortion measure.
struct Stat {
  double max = 0;
  double mean = 0;
};

struct DistortionStats {
  Stat sqrt_tau;     // √τ = max(σa, 1/σb)
  Stat sigma_a;      // σa
  Stat inv_sigma_b;  // 1/σb
  Stat k;            // small dilatation (σa − σb)/(σa + σb)
};

struct StageTimings {
  double scp_s = 0;     // SCP incl. CETM
  double cetm_s = 0;    // CETM part of scp_s
  double cut_s = 0;     // cut graph
  double layout_s = 0;  // layout + its checks
  double stats_s = 0;   // distortion statistics
  double total_s = 0;
};

// How the final metric was turned into UVs: developed across the dual tree (exact for a flat
// metric) or, for a metric that is not flat, the least-squares conformal layout of its faces.
enum class LayoutMethod { kDevelop, kLscm };
const char* to_string(LayoutMethod m) noexcept;  // "develop" | "lscm"

struct Report {
  Status status = Status::kError;
  std::string message;    // what happened, with the numbers
  scp::Summary scp;       // per-iteration history, final metric (scp.e)
  layout::CutGraph cut;   // cut edges and the cut mesh (vt per cut vertex)
  layout::Layout layout;  // UVs per cut vertex and the layout checks
  LayoutMethod layout_method = LayoutMethod::kDevelop;
  DistortionStats distortion;    // of the final metric vs. the input metric
  int32_t flips = 0;             // flipped + degenerate UV triangles
  double worst_angle_error = 0;  // max over constrained vertices |K(e) − K0| (rad)
  int32_t num_constrained = 0;   // vertices with a curvature target
  int32_t num_cones = 0;         // cones of the map: constrained vertices whose target is
                                 // not flat, plus the free cones (num_free_cones)
  // The targets with every free interior vertex given the angle sum of the final metric:
  // such a vertex is a cone whose angle the optimization chose (cut and layout go through
  // it); free boundary vertices stay NaN. These are the cones the UV map has.
  std::vector<double> final_targets;
  int32_t num_free_cones = 0;  // free interior vertices whose final angle is not 2π
  // The smallest corner angle of the input metric e0 (rad) and its face: a run that fails or
  // ends not flat on a mesh with slivers below 0.1° says so (they stall the SCP there).
  double min_input_angle = 0;
  int32_t min_input_angle_face = -1;
  int32_t threads_used = 1;      // threads of the run: Settings::num_threads (0: all CPUs),
                                 // 1 under an address-space limit (kernels/blas_buffers.h)
  TightestBound tightest_bound;  // computed only when the bounds stopped the run
  StageTimings timings;
  Settings settings;  // the effective settings
};

// theta_hat: per vertex the target angle sum (radians), NaN = free (no curvature row).
// Errors (Expected): invalid settings or input sizes, invalid bounds, a failed stage setup.
[[nodiscard]] Expected<Report> parametrize(const mesh::Mesh& mesh,
                                           const mesh::Topology& topo,
                                           const std::vector<double>& theta_hat,
                                           const Settings& settings,
                                           const scp::ProgressCallback& progress = {});

// Per-face (A0, η0) of a reference UV map [CLW16 §6.2.3, Eq. 10], the UVs first scaled so
// that their total area equals the 3D area. Errors name the first bad face.
[[nodiscard]] Expected<std::vector<metric::MetricCoords>> reference_coords(
    const mesh::Topology& topo,
    const Eigen::VectorXd& e0,
    const std::vector<mesh::Vec2>& uvs,
    const std::vector<mesh::Tri>& face_uvs);

// Distortion statistics of metric e against e0 (both valid metrics).
[[nodiscard]] DistortionStats distortion_stats(const mesh::Topology& topo,
                                               const Eigen::VectorXd& e0,
                                               const Eigen::VectorXd& e);

}  // namespace bdflat::pipeline
