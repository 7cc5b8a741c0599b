// ProblemBuilder: the SCP subproblem of [CLW16 §6.1, §7.1-§7.2, §8.1] as an ipm::Problem,
//   min E(e) + λ_l ‖J_l e − r_l‖∞   (soft, §7.2)   or   min E(e) s.t. J_l e = r_l (Eq. 12/13)
//   (+ the proximal term of BuilderSettings::proximal_weight, ours, if set)
//   s.t. the variant's distortion cones and every user bound (Eq. 6-8, one Q³ per bound),
// with r_l = K0 − K(e_l) (J_l e_l = 0, §7.1) and λ_l = 100·E(e_l)/‖r_l‖∞.
// Units: the solver variables are x_e = e / scale, scale = mean(e0), so the data are O(1).
// Invariant: the sparsity pattern of P, A, G (explicit zeros included) is fixed at create();
// linearize() only rewrites values, so ipm::Solver reuses its symbolic analysis.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "curvature/curvature.h"
#include "ipm/problem.h"
#include "kernels/expected.h"
#include "mesh/mesh.h"
#include "metric/triangle_metric.h"
#include "variants/variant.h"

namespace bdflat::variants {

// Squared lengths below this fraction of the mean (x = e / mean(e0)) count as this in the
// proximal term's denominators: penner-closed-myles/focal-octa's slivers (x down to 4e-11)
// made P's diagonal span 1e21 and the IPM stopped with no descent at SCP step 4.
inline constexpr double kProximalFloor = 1e-2;

struct BuilderSettings {
  Variant variant = Variant::kV1;  // energy and default bounds [§8.1]
  bool hard_curvature = false;  // true: linearized equality J e = r (Eq. 12); false: soft ∞-norm
  double lambda_factor = 100.0;  // λ_l = lambda_factor·max(E(e_l), energy_floor)/‖r_l‖∞ [§7.2]
  double energy_floor = 1.0;  // keeps λ > 0 where E(e_l) = 0 (V3/V4 at e0; paper: none)
  // Minimal-change (Newton-like) subproblem for the SCP endgame (soft mode: not with
  // hard_curvature): variables d (change) and s (uniform scale) with
  //   |e − s·e_l| ≤ d·e_l per edge (2|E| rows),  |s − 1| ≤ d (2 rows),
  //   min  d + min_change_lambda·‖J_l e − r_l‖∞ + min_change_energy_weight·E(e)/max(E_l, floor)
  // under the same cones: the smallest relative edge change that meets the linearized
  // curvature inside the bounds, ties broken by the energy. K is scale invariant (J_l e_l = 0,
  // [§7.1]), so s only buys slack where e_l sits on a bound. The step is O(‖r_l‖), so the
  // linearization error is O(‖r_l‖²) (see scp::Settings::endgame_threshold). Measured
  // alternative (dropped): least squares Σ Δ_e² (one Q³ per edge) with the hard Eq. 12 was
  // slower per step and converged only linearly on the test disk.
  bool min_change = false;
  double min_change_lambda = 1e3;          // weight of the curvature residual (per radian)
  double min_change_energy_weight = 1e-2;  // weight of E/E_l (ties among minimal changes)
  // Proximal term (not in [CLW16]; not with min_change): ½ρ Σ_e ((x_e − x_l,e)/m_e)² added to
  // the objective, x = e / scale, m_e = max(x_l,e, kProximalFloor), ρ = proximal_weight·E(e_l):
  // the step prefers, among points of nearly equal E + λ‖·‖∞, the one with the smallest
  // relative change, where the linearized curvature [§7.1] is closest to the truth. ρ has no
  // energy floor: with max(E_l, 1) the V5 energy (~1e-8 at its optimum) grew 100–10⁶×. 0: off
  // (the [CLW16] subproblem).
  double proximal_weight = 0;
  // Total-curvature rows (ours, not [CLW16]; the soft V1 subproblem only, ignored otherwise):
  // where some referenced vertex is free (a boundary, free cone angles), the ∞-norm term of
  // §7.2 lets every constrained vertex keep a residual of the same sign, and their sum must
  // later go to the free vertices at once (igl camelhead, SCP iteration 28: max |r| 0.017 rad
  // but Σ r = 2.44 rad, of 6.60 at e0). Two rows make the linearized sum fall with the max:
  //   |Σ_c (r_c − J_c e)| ≤ κ u,  κ = total_curvature_factor·max(1, |Σ_c r_c| / ‖r_l‖∞)
  // (u the ∞-norm bound). The angles of all corners sum to πF, so Σ_c J_c = −Σ_free J_f: the
  // row has entries only at the faces of free vertices. Always feasible (u is free); with a
  // closed, fully constrained mesh there are no rows (Σ_c r_c = 0 by Gauss–Bonnet). Measured
  // (bench/RESULTS.md, "Session 24"): ½ against off, V1: cowhead 46 -> 36 SCP iterations,
  // camelhead 43 -> 37; V4 on the disks was 32–66% higher in energy with them, so V1 only.
  // 0: off.
  double total_curvature_factor = 0;
  // λ_l's residual floor (rad): λ_l = lambda_factor·max(E_l, energy_floor)/max(‖r_l‖∞, this).
  // At a flat e_l (scp's flat descent, ‖r_l‖∞ ~ 1e-12) the paper's rule would give λ ~ 1e14·E.
  double lambda_residual_floor = 1e-14;

  [[nodiscard]] Status validate() const;
};

// Where the unknowns sit in the solver's x.
struct VariableLayout {
  int32_t num_edges = 0;  // x[0, num_edges) = e / scale
  int32_t t = -1;         // V1: max τ_i (σa² ≤ t);  V4: max 2|η_i|
  int32_t y = -1;         // V1: min σb² (t·y ≥ 1)
  int32_t u = -1;         // soft curvature term: |J e − r|_v ≤ u
  int32_t d = -1;         // min_change: max relative change, |x_e − s·x_l,e| ≤ d·x_l,e
  int32_t s = -1;         // min_change: uniform scale of x_l, |s − 1| ≤ d
  int32_t face_aux =
      -1;  // V2: per face f, x[face_aux + 3f + {0,1,2}] = (a_f ≥ σa², y_f ≤ σb², b_f ≥ 1/y_f)
  int32_t num_variables = 0;
};

// What each second-order cone of the problem means (for tests and diagnostics).
enum class ConeKind {
  kTauUpper,     // V1: (t − A, 2η) ∈ Q³
  kTauLower,     // V1: (A − y, 2η) ∈ Q³
  kHyperbolic,   // V1: (t + y, t − y, 2) ∈ Q³;  V2 per face: (b + y_f, b − y_f, 2)
  kEtaUpper,     // V4: (t, 2η) ∈ Q³
  kAuxSigmaA,    // V2: (a_f − A, 2η) ∈ Q³
  kAuxSigmaB,    // V2: (A − y_f, 2η) ∈ Q³
  kBoundSigmaA,  // (Ca − A, 2η) ∈ Q³   [Eq. 6]
  kBoundSigmaB,  // (A − Cb, 2η) ∈ Q³   [Eq. 7]
  kBoundK,       // (A (CK−1)/(CK+1), 2η) ∈ Q³   [Eq. 8]
};
const char* to_string(ConeKind k) noexcept;

struct ConeTag {
  ConeKind kind = ConeKind::kTauUpper;
  mesh::Index face = mesh::kInvalid;  // kInvalid for the global hyperbolic cone of V1
  int32_t first_row = 0;              // first row of the cone in G
};

struct Linearization {
  double energy = 0;        // E(e_l) of the variant
  double residual_inf = 0;  // ‖K0 − K(e_l)‖∞ over the constrained vertices (rad)
  double lambda = 0;        // λ_l (0 in hard mode or without constrained vertices)
};

struct BuilderInput {
  const mesh::Topology* topology = nullptr;     // must outlive the builder
  Eigen::VectorXd e0;                           // original squared lengths, one per edge
  Eigen::VectorXd target_curvature;             // K0 per vertex (rad); read where constrained
  std::vector<uint8_t> constrained;             // per vertex: 1 = curvature row (V_c)
  std::vector<FaceBounds> bounds;               // per face, effective (see effective_bounds())
  std::vector<metric::MetricCoords> reference;  // V5: (A0, η0) per face; else empty
};

class ProblemBuilder {
 public:
  // Validates the input (sizes, e0 a valid metric, finite targets, bounds) and fixes the
  // pattern. Errors are kInvalidArgument naming the field / vertex / face.
  static Expected<ProblemBuilder> create(BuilderInput input, const BuilderSettings& settings);

  // Rewrites the values for the linearization at e_l (a valid metric, original units).
  Expected<Linearization> linearize(const Eigen::VectorXd& e_l);

  [[nodiscard]] const ipm::Problem& problem() const { return problem_; }
  [[nodiscard]] const VariableLayout& layout() const { return layout_; }
  [[nodiscard]] const std::vector<ConeTag>& cone_tags() const { return tags_; }
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] int32_t num_constrained() const { return num_constrained_; }
  [[nodiscard]] const BuilderSettings& settings() const { return settings_; }
  [[nodiscard]] const std::vector<double>& face_weights() const { return weights_; }

  [[nodiscard]] bool has_min_change() const { return layout_.s >= 0; }
  // First of the two total-curvature rows in G (BuilderSettings::total_curvature_factor: "+"
  // then "−"), -1 if the subproblem has none.
  [[nodiscard]] int32_t total_curvature_row() const { return total_row_; }

  // The linear model of the last linearize() at e (original units):
  //   ‖K0 − K(e_l) − J_l (e − e_l)‖∞ over V_c   [CLW16 §7.1, Eq. 13]
  // (the curvature error the SOCP "predicts" at e; at e = e_l it is ‖r_l‖∞). 0 if |V_c| = 0; NaN
  // before the first linearize() or for a wrong-sized e.
  [[nodiscard]] double model_error(const Eigen::VectorXd& e) const;
  // e (original units) from a solver point x.
  [[nodiscard]] Eigen::VectorXd edge_lengths(const Eigen::VectorXd& x) const;
  // The variant's energy E(e) [§8.1], evaluated with metric::distortion.
  [[nodiscard]] double energy(const Eigen::VectorXd& e) const;
  // A solver point for e whose auxiliary variables are set to their tightest values
  // (t = max τ, y = 1/t, ... ; u = 0), e.g. to evaluate the slack h − G x at e.
  [[nodiscard]] Eigen::VectorXd point_at(const Eigen::VectorXd& e) const;
  // Largest relative violation of the face bounds at e: max over faces of
  // (σa² − Ca)/Ca, (Cb − σb²)/Cb, (K² − CK)/CK (≤ 0 inside; +inf for an invalid triangle).
  [[nodiscard]] double max_bound_violation(const Eigen::VectorXd& e) const;
  // Uniform scales c with c·e inside the σ bounds: [max_f Cb/σb², min_f Ca/σa²] (K and the
  // curvature are scale invariant [§7.1]); empty (first > second) if no such c exists.
  [[nodiscard]] std::pair<double, double> feasible_scale_range(const Eigen::VectorXd& e) const;
  // The uniform scale c inside feasible_scale_range(e) (searched in [1e-6, 1e6]) that minimizes
  // E(c·e), by golden section on log c (E(c·e) is convex in log c for V1, V2 and V4: a max or
  // sum of max(c a, 1/(c b))-like terms); 1 if the range is empty or if 1 is inside it and no c
  // lowers E below E(e); the range's end nearest to 1 if the range misses [1e-6, 1e6].
  [[nodiscard]] double best_uniform_scale(const Eigen::VectorXd& e) const;
  // The weights of later linearize() calls (the pattern is unchanged, so the solver's analysis
  // is kept): proximal_weight (used only if the builder was created with one > 0, which made
  // its entries) and lambda_residual_floor; both validated as in BuilderSettings.
  [[nodiscard]] Status set_step_weights(double proximal_weight, double lambda_residual_floor);
  // Per-edge multipliers c_e of the proximal term, ½ρ Σ_e c_e ((x_e − x_l,e)/m_e)², for later
  // linearize() calls (the pattern is unchanged): the SCP loop's local damping
  // (scp/local_damping.h). Empty: all 1. Errors (kInvalidArgument, the builder unchanged) for
  // a size other than the edge count or a value that is not finite and >= 1; a no-op on a
  // builder created without a proximal term.
  [[nodiscard]] Status set_edge_proximal_scale(Eigen::VectorXd scale);
  [[nodiscard]] const BuilderInput& input() const { return input_; }

 private:
  ProblemBuilder() = default;
  void assemble();
  void add_face_cones(mesh::Index f,
                      std::vector<Eigen::Triplet<double, int32_t>>* trip,
                      std::vector<double>* h,
                      int32_t* row);
  void add_objective();
  void map_jacobian();
  // Total-curvature rows (builder_total_curvature.cpp): pattern (assemble), value slots
  // (map_jacobian), values at x_l from the Jacobian and r_l (linearize).
  void add_total_curvature_rows(std::vector<Eigen::Triplet<double, int32_t>>* trip,
                                std::vector<double>* h,
                                int32_t* row);
  void map_total_curvature_rows();
  void write_total_curvature_rows(const Eigen::VectorXd& r, double residual_inf);

  const mesh::Topology* topo_ = nullptr;
  BuilderSettings settings_;
  BuilderInput input_;
  double scale_ = 1.0;
  std::vector<metric::LinearMetricMap> maps_;  // per face, for scaled lengths e / scale
  std::vector<double> weights_;                // per face: area fraction w_i [§8.1]
  std::vector<mesh::Index> constrained_vertices_;
  // Hard mode: the constrained vertices with an equality row (index c into
  // constrained_vertices_). One per closed, fully constrained component is left out: there
  // Σ_v K_v = 2πχ for every metric, so the rows of J sum to 0 and A would be rank deficient.
  std::vector<int32_t> eq_rows_;
  int32_t num_constrained_ = 0;
  int32_t num_nonneg_ = 0;
  VariableLayout layout_;
  std::vector<ConeTag> tags_;
  std::optional<curvature::CurvatureJacobian> jacobian_;  // fixed pattern, refilled per l
  // min_change: first of its 2|E| + 2 rows, the slots of their d, s coefficients in G, and the
  // energy part of q / P (and the offset) before the per-linearize() weight.
  int32_t change_first_row_ = -1;
  std::vector<int32_t> change_slots_;  // per edge row: the d slot, then the s slot
  Eigen::VectorXd q_energy_;
  Eigen::VectorXd p_energy_;
  double offset_energy_ = 0.0;
  void write_change_rows(double energy_l);
  std::vector<int32_t> prox_slots_;  // proximal term: per edge, its diagonal slot in P
  void write_proximal_terms(double energy_l);
  Eigen::VectorXd prox_edge_scale_;  // c_e of set_edge_proximal_scale (empty: all 1)
  Eigen::VectorXd x_l_;              // e_l / scale of the last linearize() (empty before)
  Eigen::VectorXd r_l_;              // r_l = K0 − K(e_l) per constrained vertex
  std::vector<int32_t> jac_plus_;    // per nonzero of J: value slot in G (or A), -1 if unused
  std::vector<int32_t> jac_minus_;   // per nonzero of J: value slot of the "−" row in G
  int32_t total_row_ = -1;           // total-curvature rows: the "+" row in G (-1: none)
  // Per nonzero k of J in a free vertex's row: k and its value slots in the "+" / "−" rows;
  // total_u_: the slots of u in both rows.
  struct TotalEntry {
    int32_t k, plus, minus;
  };
  std::vector<TotalEntry> total_entries_;
  std::array<int32_t, 2> total_u_ = {-1, -1};
  ipm::Problem problem_;
};

}  // namespace bdflat::variants
