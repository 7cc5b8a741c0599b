// CETM finisher [CLW16 §8.2; SSP08 = Springborn, Schröder, Pinkall 2008, "Conformal
// Equivalence of Triangle Meshes"]: find per-vertex log scale factors u with
//   l_ij = exp(u_i + u_j) · l0_ij  (squared lengths; lengths scale by exp((u_i+u_j)/2))
// such that the angle sum at every targeted vertex equals its target Θ_v. Newton's method
// on the convex SSP08 energy F(u): ∇F_v = Θ_v − Σα_v, ∇²F = L (cotangent Laplacian,
// w_ij = ½(cot α + cot β)), with a backtracking line search.
// Free vertices (target NaN: a free boundary, or an interior cone whose angle is left to the
// optimization) keep u_v = 0: they are not unknowns, so their angle sums are whatever the
// metric gives (the Dirichlet problem of SSP08 §3.1 with zero boundary scale; the layout is
// still flat: a free interior vertex becomes a cone at that angle, pipeline.cpp).
// In a component in which every vertex is targeted, L is singular (constants); the lowest
// targeted vertex of such a component is pinned at u = 0 (gauge), which is exact when the
// targets satisfy Gauss–Bonnet (checked: |Σ(flat − Θ) − 2πχ| <= 1e-9 (1 + #vertices), else a
// kInvalidCones error; a smaller residual remains as the pin's error and is reported).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <string>
#include <vector>

#include "kernels/expected.h"
#include "mesh/mesh.h"

namespace bdflat::cetm {

enum class Status {
  kConverged,            // max |Σα_v − Θ_v| <= tol_angle_abs over targeted vertices (at the
                         // gauge pin: <= tol + the Gauss–Bonnet residual of the targets), or
                         // <= tol_angle_floor where Newton stopped gaining (Settings)
  kMaxIterations,        // max_iterations Newton steps without converging
  kLineSearchFailed,     // no step s >= min_step decreased F or the error
  kTriangleInequality,   // every step s >= min_step that was tried broke a triangle inequality
                         // (the Newton path runs into degenerate triangles; metric left valid)
  kFactorizationFailed,  // CHOLMOD could not factor the Hessian
  kStopped,              // Settings::should_stop said so (a time limit, a cancel)
};
const char* to_string(Status s) noexcept;

struct Settings {
  int max_iterations = 50;       // Newton iterations
  double tol_angle_abs = 1e-12;  // stop when max angle-sum error (radians) <= this
  // The rounding floor of the angle sums: at or below this error, a Newton step that does not
  // halve it (or a line search that finds no decrease) ends the solve as converged. Newton
  // converges quadratically down to the floor and then only stirs rounding: bff-input/kitten
  // (106K faces, from e0) reaches 1.29e-11 after 4 iterations and stayed within 1.27-1.32e-11
  // for the 46 iterations left to max_iterations (12.7 s instead of 1.3 s; bench/RESULTS.md,
  // session 22). 0: only tol_angle_abs ends it. The SCP's flat test is 1e-10 (scp::Settings).
  double tol_angle_floor = 1e-10;
  double armijo = 1e-4;      // sufficient decrease: F(u+sδ) <= F(u) + armijo·s·∇Fᵀδ
  double step_shrink = 0.5;  // backtracking factor for s
  int max_backtracks = 60;   // cap on the number of step reductions per iteration
  double min_step = 1e-6;  // stop (kTriangleInequality / kLineSearchFailed) if only s < this works
  // Asked before each Newton step; true ends the solve (kStopped, the metric reached so far).
  // The SCP passes its time limit and cancel hook (a CETM on 100K triangles takes 10-30 s).
  std::function<bool()> should_stop;
  [[nodiscard]] bdflat::Status validate() const;
};

struct IterationInfo {
  int iteration = 0;             // 0 = the start point
  double max_angle_error = 0.0;  // max_v |Σα_v − Θ_v| (radians) after the iteration
  double energy = 0.0;           // F(u) after the iteration
  double step = 0.0;             // accepted step length s (0 for iteration 0)
  int backtracks = 0;            // halvings needed
};

struct Summary {
  Status status = Status::kMaxIterations;
  std::string message;                 // the stopping rule, with the numbers
  std::vector<IterationInfo> history;  // one entry per iteration, starting with 0
  int iterations = 0;                  // Newton steps taken
  double max_angle_error = 0.0;        // max_v |Σα_v − Θ_v| at the returned u
  double gauss_bonnet_residual = 0.0;  // max over fully targeted components of
                                       // |Σ(flat − Θ) − 2πχ|: the gauge pin's error floor
  Eigen::VectorXd u;                   // per vertex, 0 for free / unreferenced vertices
  Eigen::VectorXd e;                   // final squared lengths exp(u_i+u_j) e0_ij, valid metric
};

// Θ_v per vertex (radians) or NaN for free vertices; unreferenced vertices are ignored.
// e0 must be a valid metric (curvature::check_metric). Errors: sizes, invalid e0,
// Gauss–Bonnet violated in a fully targeted component, invalid settings.
[[nodiscard]] Expected<Summary> solve(const mesh::Topology& topo,
                                      const Eigen::VectorXd& e0,
                                      const Eigen::VectorXd& target_angle_sums,
                                      const Settings& settings = {});

// ---- Building blocks (exposed for tests and benchmarks).
// e(u)_ij = exp(u_i + u_j) e0_ij.
[[nodiscard]] Eigen::VectorXd scaled_metric(const mesh::Topology& topo,
                                            const Eigen::VectorXd& e0,
                                            const Eigen::VectorXd& u);
// SSP08 energy, up to a constant, as a function of u at all vertices (the solver varies
// only the unknowns, so the terms of fixed vertices are constants along its path):
//   F(u) = Σ_T 2 f_T(λ) − Σ_v (n_v π − Θ_v) u_v,  f_T = ½Σ_k α_k λ_k + Σ_k Л(α_k),
//   λ_k = log l_k, Л = Milnor's Lobachevsky function, n_v = #faces at v.
// ∂F/∂u_v = Θ_v − Σα_v. NaN targets are treated as Θ_v = 0 here (u_v must stay fixed).
[[nodiscard]] double energy(const mesh::Topology& topo,
                            const Eigen::VectorXd& e0,
                            const Eigen::VectorXd& u,
                            const Eigen::VectorXd& target_angle_sums);
// ∇F = Θ − Σα per vertex (0 where Θ is NaN), at the metric exp(u_i+u_j) e0.
[[nodiscard]] Eigen::VectorXd energy_gradient(const mesh::Topology& topo,
                                              const Eigen::VectorXd& e0,
                                              const Eigen::VectorXd& u,
                                              const Eigen::VectorXd& target_angle_sums);
// ∇²F = L, the full |V|x|V| cotangent Laplacian at exp(u_i+u_j) e0 (symmetric, PSD), built by
// the same fixed-pattern assembly as the solver.
[[nodiscard]] Eigen::SparseMatrix<double, Eigen::ColMajor, int32_t> energy_hessian(
    const mesh::Topology& topo, const Eigen::VectorXd& e0, const Eigen::VectorXd& u);
// Lobachevsky function Л(x) = −∫_0^x log|2 sin t| dt = ½ Cl₂(2x).
[[nodiscard]] double lobachevsky(double x);

}  // namespace bdflat::cetm
