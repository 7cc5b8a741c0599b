// Least-change flattening: the nearest flat metric in relative edge change, by Gauss–Newton
// steps of minimum norm on the curvature equations K_v(e) = K0_v over the constrained vertices
// [CLW16 §5 Eq. 4, App. C]. In log coordinates z = log e, with Ĵ = ∂K/∂z = J·diag(e) (rows of
// the constrained vertices) and r = K0 − K(e), each step is
//   δ = Ĵᵀ y,  (Ĵ Ĵᵀ + β I) y = r,   e ← e ∘ exp(s δ),  s = 1, ½, ¼, …
// the minimum-norm solution of the linearized equations Ĵ δ = r (a |V_c|×|V_c| sparse SPD
// system, CHOLMOD), with s the first that gives a valid, admissible metric with a lower
// ‖K − K0‖∞. Near a flat metric where Ĵ has full row rank the error falls quadratically.
// This is ours, not [CLW16]'s: the SCP loop uses it as a finisher beside CETM [§8.2]. CETM
// moves only |V| conformal scale factors and so spreads a correction over the whole mesh;
// this moves every edge a little, so the distortion of the start metric is nearly kept.
// β: on a closed component whose every vertex is constrained, Σ_v K_v = 2πχ makes 1 a null
// vector of Ĵᵀ; β = 1e-10·mean diag makes the system definite, and Ĵᵀ1 = 0 keeps the step
// unchanged (K is scale invariant, Ĵ 1_E = 0 [§7.1], so no step changes the global scale).
// Invariant: the returned metric is valid, admissible and no farther from flat than the start.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "curvature/curvature.h"
#include "kernels/expected.h"
#include "kernels/spd_factorization.h"
#include "mesh/mesh.h"

namespace bdflat::flatten {

enum class Status {
  kFlat,           // ‖K − K0‖∞ <= tol_abs
  kMaxIterations,  // max_iterations steps without reaching tol_abs
  kSlow,           // max_slow_steps steps in a row each kept more than max_ratio of the error:
                   // not converging like Newton
  kNoDescent,      // no step s >= 2^-max_halvings gave a valid, admissible, lower-error metric
  kFactorization,  // CHOLMOD could not factor Ĵ Ĵᵀ + β I
};
const char* to_string(Status s) noexcept;  // "flat", "max_iterations", "slow", ...

struct Settings {
  double tol_abs = 1e-10;       // flat when ‖K − K0‖∞ <= this (radians)
  int32_t max_iterations = 30;  // Gauss–Newton steps
  int32_t max_halvings = 20;    // backtracking halvings of s per step
  // A step that leaves err_new > max_ratio·err_old is slow: quadratic convergence gives
  // ratios of ~err_old (1e-2 and below), a step cut by the line search ~1 − s. Damped steps
  // often come first (penner-closed-myles/femur at 0.047 rad: 0.68), so only max_slow_steps
  // in a row stop the iteration.
  double max_ratio = 0.5;
  int32_t max_slow_steps = 3;
  // Once flat (<= tol_abs; a flat start too), steps go on while each halves the error, down
  // to the rounding floor: residuals of 1e-12 that share a sign over a region add up along a
  // seam (N × 1e-12), so the layout's seams close only to that (bff-input/kitten, 53K
  // vertices: bench/RESULTS.md, session 22). The SCP polishes its final flat metric so.
  bool polish_to_floor = false;
  [[nodiscard]] bdflat::Status validate() const;
};

struct Result {
  Status status = Status::kNoDescent;
  std::string message;         // the stopping rule with its numbers
  Eigen::VectorXd e;           // the last accepted metric (the start if no step was taken)
  double error = 0;            // ‖K(e) − K0‖∞ over the constrained vertices
  int32_t iterations = 0;      // accepted steps
  std::vector<double> errors;  // ‖K − K0‖∞ at the start and after each accepted step
  double max_log_change = 0;   // max_e |log(e/e_start)| of the returned metric
};

// Admissible(e): false rejects a trial point (e.g. outside the distortion bounds); empty: all.
using Admissible = std::function<bool(const Eigen::VectorXd&)>;

// The Gauss–Newton system of one problem (topology, targets, constrained vertices). It keeps
// the symbolic analysis of Ĵ Ĵᵀ across calls, so the SCP loop's repeated attempts order once.
class LeastChange {
 public:
  // Errors (kInvalidArgument) for sizes. topo must outlive the object.
  static Expected<LeastChange> create(const mesh::Topology& topo,
                                      Eigen::VectorXd target_curvature,
                                      std::vector<uint8_t> constrained);
  // From the valid metric e_start toward K(e) = target on the constrained (referenced)
  // vertices; errors for a wrong size, an invalid start or invalid settings.
  [[nodiscard]] Expected<Result> flatten(const Eigen::VectorXd& e_start,
                                         const Settings& settings = {},
                                         const Admissible& admissible = {});
  // One step's direction δ at the valid metric e (see least_change_direction).
  [[nodiscard]] Expected<Eigen::VectorXd> direction(const Eigen::VectorXd& e);
  [[nodiscard]] int32_t num_analyses() const noexcept;  // symbolic analyses so far

 private:
  explicit LeastChange(const mesh::Topology& topo);
  [[nodiscard]] double error(const Eigen::VectorXd& e) const;
  [[nodiscard]] Expected<Eigen::VectorXd> step_direction(const Eigen::VectorXd& e);

  const mesh::Topology* topo_;
  Eigen::VectorXd target_;
  std::vector<uint8_t> constrained_;
  curvature::CurvatureJacobian jac_;
  std::vector<mesh::Index> rows_;   // constrained referenced vertices, in vertex order
  curvature::SparseMatrix select_;  // |rows| x |V| row selection
  kernels::SpdFactorization chol_;
};

// From the valid metric e_start (curvature::check_metric), toward K(e) = target on the vertices
// with constrained[v] = 1 (referenced ones). Errors (kInvalidArgument) for sizes, an invalid
// start or invalid settings; the outcome is Result::status.
[[nodiscard]] Expected<Result> least_change_flatten(const mesh::Topology& topo,
                                                    const Eigen::VectorXd& e_start,
                                                    const Eigen::VectorXd& target_curvature,
                                                    const std::vector<uint8_t>& constrained,
                                                    const Settings& settings = {},
                                                    const Admissible& admissible = {});

// One step's direction δ (log scale per edge) at e: the minimum-norm solution of Ĵ δ = r
// (exposed for tests: compared with a dense pseudo-inverse). Error if the factorization fails.
[[nodiscard]] Expected<Eigen::VectorXd> least_change_direction(
    const mesh::Topology& topo,
    const Eigen::VectorXd& e,
    const Eigen::VectorXd& target_curvature,
    const std::vector<uint8_t>& constrained);

}  // namespace bdflat::flatten
