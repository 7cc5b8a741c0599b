// ProblemBuilder: validation, pattern assembly and per-iteration value updates of the SCP
// subproblem [CLW16 §7.1-§7.2]. The cone blocks depend on e0 only (A, η are linear in e,
// §4.3), so linearize() rewrites just the Jacobian slots of G (or A), h (r_l) and q (λ_l).
#include "variants/problem_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "variants/builder_detail.h"

namespace bdflat::variants {

using detail::Triplet;

const char* to_string(ConeKind k) noexcept {
  switch (k) {
    case ConeKind::kTauUpper:
      return "tau_upper";
    case ConeKind::kTauLower:
      return "tau_lower";
    case ConeKind::kHyperbolic:
      return "hyperbolic";
    case ConeKind::kEtaUpper:
      return "eta_upper";
    case ConeKind::kAuxSigmaA:
      return "aux_sigma_a";
    case ConeKind::kAuxSigmaB:
      return "aux_sigma_b";
    case ConeKind::kBoundSigmaA:
      return "bound_sigma_a";
    case ConeKind::kBoundSigmaB:
      return "bound_sigma_b";
    case ConeKind::kBoundK:
      return "bound_k";
  }
  return "?";
}

Status BuilderSettings::validate() const {
  if (!(lambda_factor > 0.0) || !std::isfinite(lambda_factor)) {
    return make_error(ErrorCode::kInvalidArgument, "BuilderSettings.lambda_factor must be > 0");
  }
  if (!(energy_floor >= 0.0) || !std::isfinite(energy_floor)) {
    return make_error(ErrorCode::kInvalidArgument, "BuilderSettings.energy_floor must be >= 0");
  }
  if (min_change && (hard_curvature || proximal_weight > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "BuilderSettings.min_change excludes hard_curvature and proximal_weight");
  }
  if (!(proximal_weight >= 0.0) || !std::isfinite(proximal_weight)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "BuilderSettings.proximal_weight must be >= 0 and finite");
  }
  if (!(total_curvature_factor >= 0.0) || !std::isfinite(total_curvature_factor)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "BuilderSettings.total_curvature_factor must be >= 0 and finite");
  }
  if (!(lambda_residual_floor > 0.0) || !std::isfinite(lambda_residual_floor)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "BuilderSettings.lambda_residual_floor must be > 0 and finite");
  }
  if (!(min_change_lambda > 0.0) || !std::isfinite(min_change_lambda) ||
      !(min_change_energy_weight >= 0.0) || !std::isfinite(min_change_energy_weight)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "BuilderSettings: min_change_lambda must be > 0, min_change_energy_weight "
                      ">= 0 (both finite)");
  }
  return ok();
}

namespace {

Status check_input(const BuilderInput& in, Variant variant) {
  auto bad = [](const std::string& m) { return make_error(ErrorCode::kInvalidArgument, m); };
  if (in.topology == nullptr) return bad("builder input: no topology");
  const mesh::Topology& topo = *in.topology;
  if (in.e0.size() != topo.num_edges) {
    return bad("builder input: e0 has " + std::to_string(in.e0.size()) + " entries for " +
               std::to_string(topo.num_edges) + " edges");
  }
  if (auto st = curvature::check_metric(topo, in.e0); !st) {
    return bad("builder input: e0 is not a valid metric: " + st.error().message);
  }
  if (in.target_curvature.size() != topo.num_vertices ||
      in.constrained.size() != static_cast<size_t>(topo.num_vertices)) {
    return bad("builder input: targets / constrained must have one entry per vertex");
  }
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (in.constrained[static_cast<size_t>(v)] && !std::isfinite(in.target_curvature[v])) {
      return bad("builder input: target curvature of vertex " + std::to_string(v) +
                 " is not finite");
    }
  }
  if (in.bounds.size() != static_cast<size_t>(topo.num_faces)) {
    return bad("builder input: bounds must have one entry per face (use effective_bounds)");
  }
  for (size_t f = 0; f < in.bounds.size(); ++f) {
    if (auto st = in.bounds[f].validate(); !st) {
      return bad("bounds of face " + std::to_string(f) + ": " + st.error().message);
    }
  }
  if (variant == Variant::kV5 && in.reference.size() != static_cast<size_t>(topo.num_faces)) {
    return bad("variant v5 needs a reference map (A0, eta0) for every face");
  }
  return ok();
}

// Indices c of `vertices` (the constrained, referenced ones) whose curvature rows are
// linearly independent: Gauss–Bonnet gives Σ_v K_v(e) = 2πχ on a closed component for every
// metric, so there Σ_v ∂K_v/∂e = 0 [CLW16 App. C]; if all its vertices are constrained, the
// row of its highest-index vertex is implied by the others (targets summing to 2πχ) and left
// out of the equality J e = r.
std::vector<int32_t> independent_curvature_rows(const mesh::Topology& topo,
                                                const std::vector<uint8_t>& constrained,
                                                const std::vector<mesh::Index>& vertices) {
  const auto nc = static_cast<size_t>(topo.num_components);
  std::vector<uint8_t> full(nc, 1);  // closed and every referenced vertex constrained
  std::vector<mesh::Index> last(nc, mesh::kInvalid);
  for (mesh::Index c = 0; c < topo.num_components; ++c) {
    if (topo.component_boundary_loops[static_cast<size_t>(c)] > 0) full[static_cast<size_t>(c)] = 0;
  }
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const mesh::Index h = topo.vertex_halfedge[static_cast<size_t>(v)];
    if (h == mesh::kInvalid) continue;
    const auto comp = static_cast<size_t>(topo.face_component[static_cast<size_t>(h / 3)]);
    if (!constrained[static_cast<size_t>(v)]) full[comp] = 0;
    last[comp] = v;  // v ascends: the last one seen is the highest index
  }
  std::vector<int32_t> rows;
  for (size_t c = 0; c < vertices.size(); ++c) {
    const mesh::Index v = vertices[c];
    const auto comp = static_cast<size_t>(
        topo.face_component[static_cast<size_t>(topo.vertex_halfedge[static_cast<size_t>(v)] / 3)]);
    if (!(full[comp] && v == last[comp])) rows.push_back(static_cast<int32_t>(c));
  }
  return rows;
}

}  // namespace

Expected<ProblemBuilder> ProblemBuilder::create(BuilderInput input,
                                                const BuilderSettings& settings) {
  if (auto st = settings.validate(); !st) return st.error();
  if (auto st = check_input(input, settings.variant); !st) return st.error();
  ProblemBuilder b;
  b.topo_ = input.topology;
  b.settings_ = settings;
  b.input_ = std::move(input);
  const mesh::Topology& topo = *b.topo_;
  b.scale_ = b.input_.e0.mean();
  const Eigen::VectorXd e0s = b.input_.e0 / b.scale_;
  b.maps_.resize(static_cast<size_t>(topo.num_faces));
  b.weights_.resize(static_cast<size_t>(topo.num_faces));
  double total = 0;
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const auto l0 = curvature::face_squared_lengths(topo, e0s, f);
    b.maps_[static_cast<size_t>(f)] = metric::linear_metric_map(l0);
    b.weights_[static_cast<size_t>(f)] = std::sqrt(metric::t_squared(l0));
    total += b.weights_[static_cast<size_t>(f)];
  }
  for (double& w : b.weights_) w /= total;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    if (b.input_.constrained[static_cast<size_t>(v)] &&
        topo.vertex_referenced[static_cast<size_t>(v)]) {
      b.constrained_vertices_.push_back(v);
    }
  }
  b.num_constrained_ = static_cast<int32_t>(b.constrained_vertices_.size());
  b.eq_rows_ = independent_curvature_rows(topo, b.input_.constrained, b.constrained_vertices_);
  b.jacobian_.emplace(topo);
  b.assemble();
  return b;
}

void ProblemBuilder::assemble() {
  const mesh::Topology& topo = *topo_;
  const Variant v = settings_.variant;
  const bool soft = !settings_.hard_curvature && num_constrained_ > 0;
  VariableLayout& L = layout_;
  L = VariableLayout{};
  L.num_edges = topo.num_edges;
  int32_t n = topo.num_edges;
  if (v == Variant::kV1) {
    L.t = n++;
    L.y = n++;
  }
  if (v == Variant::kV4) L.t = n++;
  if (v == Variant::kV2) {
    L.face_aux = n;
    n += 3 * topo.num_faces;
  }
  if (soft) L.u = n++;
  if (soft && settings_.min_change) {
    L.d = n++;
    L.s = n++;
  }
  L.num_variables = n;

  std::vector<Triplet> trip;
  std::vector<double> h;
  int32_t row = 0;
  const curvature::SparseMatrix& J = jacobian_->matrix();
  // Nonnegative rows: r − Jx + u ≥ 0 and Jx − r + u ≥ 0 per constrained vertex (values later).
  if (soft) {
    detail::add_jacobian_pattern(J, constrained_vertices_, topo.num_vertices, 2, L.u, &trip);
    row = 2 * num_constrained_;
    h.assign(static_cast<size_t>(row), 0.0);
  }
  add_total_curvature_rows(&trip, &h, &row);
  if (v == Variant::kV2) {  // a_f ≤ Ca, y_f ≥ Cb as linear rows (σa² ≤ a_f, y_f ≤ σb²)
    for (mesh::Index f = 0; f < topo.num_faces; ++f) {
      const FaceBounds& fb = input_.bounds[static_cast<size_t>(f)];
      trip.emplace_back(row++, L.face_aux + 3 * f + 0, 1.0);
      h.push_back(fb.has_sigma_a() ? fb.max_sigma_a_sq : 1e20);
      trip.emplace_back(row++, L.face_aux + 3 * f + 1, -1.0);
      h.push_back(-fb.min_sigma_b_sq);
    }
  }
  change_first_row_ = -1;
  if (L.d >= 0) {  // x_e − x_l·(d + s) ≤ 0, −x_e − x_l·(d − s) ≤ 0 (values: write_change_rows)
    change_first_row_ = row;
    for (int32_t e = 0; e < topo.num_edges; ++e) {
      for (double sign : {1.0, -1.0}) {
        trip.emplace_back(row, e, sign);
        trip.emplace_back(row, L.d, -1.0);
        trip.emplace_back(row++, L.s, -sign);
      }
    }
    h.resize(static_cast<size_t>(row), 0.0);
    trip.emplace_back(row, L.s, 1.0);  // s − d ≤ 1
    trip.emplace_back(row++, L.d, -1.0);
    h.push_back(1.0);
    trip.emplace_back(row, L.s, -1.0);  // −s − d ≤ −1
    trip.emplace_back(row++, L.d, -1.0);
    h.push_back(-1.0);
  }
  num_nonneg_ = row;
  problem_.cones = ipm::ConeDims{};
  problem_.cones.nonneg = num_nonneg_;
  tags_.clear();
  for (mesh::Index f = 0; f < topo.num_faces; ++f) add_face_cones(f, &trip, &h, &row);
  if (v == Variant::kV1) {  // (t + y, t − y, 2) ∈ Q³ ⇔ t·y ≥ 1, t, y ≥ 0
    tags_.push_back({ConeKind::kHyperbolic, mesh::kInvalid, row});
    trip.emplace_back(row, L.t, -1.0);
    trip.emplace_back(row, L.y, -1.0);
    trip.emplace_back(row + 1, L.t, -1.0);
    trip.emplace_back(row + 1, L.y, 1.0);
    h.insert(h.end(), {0.0, 0.0, 2.0});
    row += 3;
    problem_.cones.soc.push_back(3);
  }
  problem_.G.resize(row, n);
  problem_.G.setFromTriplets(trip.begin(), trip.end());
  problem_.G.makeCompressed();
  problem_.h = Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
  if (!soft && settings_.hard_curvature && num_constrained_ > 0) {
    std::vector<Triplet> eq;  // J x = r   [Eq. 12/13], independent rows only
    std::vector<mesh::Index> eq_vertices;
    for (int32_t c : eq_rows_) eq_vertices.push_back(constrained_vertices_[static_cast<size_t>(c)]);
    detail::add_jacobian_pattern(J, eq_vertices, topo.num_vertices, 1, -1, &eq);
    const auto p = static_cast<Eigen::Index>(eq_rows_.size());
    problem_.A.resize(p, n);
    problem_.A.setFromTriplets(eq.begin(), eq.end());
    problem_.b = Eigen::VectorXd::Zero(p);
  } else {
    problem_.A.resize(0, n);
    problem_.b.resize(0);
  }
  problem_.A.makeCompressed();
  add_objective();
  map_jacobian();
  change_slots_.clear();
  if (L.d >= 0) {
    for (int32_t r = 0; r < 2 * topo.num_edges; ++r) {
      change_slots_.push_back(detail::find_entry(problem_.G, change_first_row_ + r, L.d));
      change_slots_.push_back(detail::find_entry(problem_.G, change_first_row_ + r, L.s));
    }
  }
  if (L.d >= 0 || settings_.proximal_weight > 0) {
    q_energy_ = problem_.q;
    p_energy_ = Eigen::Map<const Eigen::VectorXd>(problem_.P.valuePtr(), problem_.P.nonZeros());
    offset_energy_ = problem_.objective_offset;
  }
  prox_slots_.clear();
  if (settings_.proximal_weight > 0) {
    for (int32_t e = 0; e < topo.num_edges; ++e) {
      prox_slots_.push_back(detail::find_entry(problem_.P, e, e));
    }
  }
}

Status ProblemBuilder::set_edge_proximal_scale(Eigen::VectorXd scale) {
  if (scale.size() != 0 && scale.size() != layout_.num_edges) {
    return make_error(ErrorCode::kInvalidArgument,
                      "edge proximal scale: " + std::to_string(scale.size()) + " values for " +
                          std::to_string(layout_.num_edges) + " edges");
  }
  for (Eigen::Index e = 0; e < scale.size(); ++e) {
    if (!std::isfinite(scale[e]) || !(scale[e] >= 1.0)) {
      return make_error(ErrorCode::kInvalidArgument,
                        "edge proximal scale: edge " + std::to_string(e) + " has " +
                            std::to_string(scale[e]) + " (must be finite and >= 1)");
    }
  }
  prox_edge_scale_ = std::move(scale);
  return ok();
}

// Proximal term (BuilderSettings::proximal_weight) at x_l:
//   ½ ρ Σ_e ((x_e − x_l,e)/m_e)²,  m_e = max(x_l,e, kProximalFloor),
//   ρ = proximal_weight·E(e_l) (no floor: V3–V5 energies near 0 would be swamped by it),
// added to the energy's q, P and offset (w_e = c_e·ρ/m_e², c_e of set_edge_proximal_scale or 1):
// P_ee += w_e, q_e −= w_e x_l,e, and offset += ½ w_e x_l,e².
void ProblemBuilder::write_proximal_terms(double energy_l) {
  const double rho = settings_.proximal_weight * std::max(energy_l, 0.0);
  problem_.q = q_energy_;  // q_u (λ_l) is written after this by linearize()
  Eigen::Map<Eigen::VectorXd> pv(problem_.P.valuePtr(), problem_.P.nonZeros());
  pv = p_energy_;
  double offset = 0.0;
  for (int32_t e = 0; e < layout_.num_edges; ++e) {
    const double xl = x_l_[e], m = std::max(xl, kProximalFloor);
    const double c = prox_edge_scale_.size() > 0 ? prox_edge_scale_[e] : 1.0;
    const double w = c * rho / (m * m);
    pv[prox_slots_[static_cast<size_t>(e)]] += w;
    problem_.q[e] -= w * xl;
    offset += 0.5 * w * xl * xl;
  }
  problem_.objective_offset = offset_energy_ + offset;
}

void ProblemBuilder::map_jacobian() {
  const curvature::SparseMatrix& J = jacobian_->matrix();
  std::vector<int32_t> slot(static_cast<size_t>(topo_->num_vertices), -1);
  for (int32_t c = 0; c < num_constrained_; ++c) {
    slot[static_cast<size_t>(constrained_vertices_[static_cast<size_t>(c)])] = c;
  }
  jac_plus_.assign(static_cast<size_t>(J.nonZeros()), -1);
  jac_minus_.assign(static_cast<size_t>(J.nonZeros()), -1);
  const bool hard = problem_.A.rows() > 0;
  std::vector<int32_t> eq_row(static_cast<size_t>(num_constrained_), -1);  // c -> row of A
  for (size_t i = 0; i < eq_rows_.size(); ++i)
    eq_row[static_cast<size_t>(eq_rows_[i])] = static_cast<int32_t>(i);
  for (int32_t col = 0; col < J.outerSize(); ++col) {
    for (int32_t k = J.outerIndexPtr()[col]; k < J.outerIndexPtr()[col + 1]; ++k) {
      const int32_t c = slot[static_cast<size_t>(J.innerIndexPtr()[k])];
      if (c < 0) continue;
      if (hard) {
        const int32_t i = eq_row[static_cast<size_t>(c)];
        if (i >= 0) jac_plus_[static_cast<size_t>(k)] = detail::find_entry(problem_.A, i, col);
      } else if (layout_.u >= 0) {
        jac_plus_[static_cast<size_t>(k)] = detail::find_entry(problem_.G, 2 * c, col);
        jac_minus_[static_cast<size_t>(k)] = detail::find_entry(problem_.G, 2 * c + 1, col);
      }
    }
  }
  map_total_curvature_rows();
}

Expected<Linearization> ProblemBuilder::linearize(const Eigen::VectorXd& e_l) {
  if (e_l.size() != topo_->num_edges) {
    return make_error(ErrorCode::kInvalidArgument, "linearize: e_l has the wrong size");
  }
  if (auto st = curvature::check_metric(*topo_, e_l); !st) {
    return make_error(ErrorCode::kInvalidArgument, "linearize: " + st.error().message);
  }
  const Eigen::VectorXd x = e_l / scale_;
  jacobian_->update(x);  // dK/dx = scale · dK/de: the Jacobian in solver units
  const Eigen::VectorXd& K = jacobian_->curvature();
  const curvature::SparseMatrix& J = jacobian_->matrix();
  Linearization lin;
  lin.energy = energy(e_l);
  Eigen::VectorXd r(num_constrained_);
  for (int32_t c = 0; c < num_constrained_; ++c) {
    const mesh::Index v = constrained_vertices_[static_cast<size_t>(c)];
    r[c] = input_.target_curvature[v] - K[v];  // r_l = K0 − K(e_l)   [Eq. 13]
  }
  lin.residual_inf = num_constrained_ > 0 ? r.lpNorm<Eigen::Infinity>() : 0.0;
  x_l_ = x;
  r_l_ = r;
  if (!prox_slots_.empty()) write_proximal_terms(lin.energy);  // before q_u = λ_l below
  const bool hard = problem_.A.rows() > 0;
  double* gv = problem_.G.valuePtr();
  double* av = problem_.A.valuePtr();
  for (size_t k = 0; k < jac_plus_.size(); ++k) {
    const double val = J.valuePtr()[k];
    if (jac_plus_[k] < 0) continue;
    if (hard) {
      av[jac_plus_[k]] = val;
    } else {
      gv[jac_plus_[k]] = val;    // row "+": s = r − J x + u
      gv[jac_minus_[k]] = -val;  // row "−": s = J x − r + u
    }
  }
  if (hard) {
    for (size_t i = 0; i < eq_rows_.size(); ++i)
      problem_.b[static_cast<Eigen::Index>(i)] = r[eq_rows_[i]];
  } else if (layout_.u >= 0) {
    for (Eigen::Index c = 0; c < num_constrained_; ++c) {
      problem_.h[2 * c] = r[c];
      problem_.h[2 * c + 1] = -r[c];
    }
    // λ_l = 100·E(e_l)/‖r_l‖∞ [§7.2]; the residual is floored (lambda_residual_floor) so a
    // flat e_l stays finite.
    lin.lambda = settings_.lambda_factor * std::max(lin.energy, settings_.energy_floor) /
                 std::max(lin.residual_inf, settings_.lambda_residual_floor);
    if (layout_.d >= 0) {
      write_change_rows(lin.energy);
      lin.lambda = settings_.min_change_lambda;
    }
    problem_.q[layout_.u] = lin.lambda;
    write_total_curvature_rows(r, lin.residual_inf);
  }
  return lin;
}

// min_change rows at x_l: |x_e − s·x_l,e| ≤ d·x_l,e (h = 0, the d and s coefficients −x_l and
// ∓x_l), and the objective
//   d + w·E(x),  w = min_change_energy_weight / max(E(e_l), energy_floor)
// (q, P and the offset of the energy scaled by w; q_u is set by linearize()).
void ProblemBuilder::write_change_rows(double energy_l) {
  double* gv = problem_.G.valuePtr();
  for (int32_t e = 0; e < layout_.num_edges; ++e) {
    const size_t k = 4 * static_cast<size_t>(e);
    gv[change_slots_[k]] = -x_l_[e];      // row "+": d
    gv[change_slots_[k + 1]] = -x_l_[e];  // row "+": s
    gv[change_slots_[k + 2]] = -x_l_[e];  // row "−": d
    gv[change_slots_[k + 3]] = x_l_[e];   // row "−": s
  }
  const double w = settings_.min_change_energy_weight / std::max(energy_l, settings_.energy_floor);
  problem_.q = w * q_energy_;
  problem_.q[layout_.d] = 1.0;
  Eigen::Map<Eigen::VectorXd>(problem_.P.valuePtr(), problem_.P.nonZeros()) = w * p_energy_;
  problem_.objective_offset = w * offset_energy_;
}

double ProblemBuilder::model_error(const Eigen::VectorXd& e) const {
  if (num_constrained_ == 0) return 0.0;
  if (x_l_.size() == 0 || e.size() != x_l_.size()) return std::numeric_limits<double>::quiet_NaN();
  // r_l − J_l (x − x_l), x = e / scale: J is stored in solver units (see linearize()).
  const Eigen::VectorXd dk = jacobian_->matrix() * (e / scale_ - x_l_);
  double worst = 0.0;
  for (int32_t c = 0; c < num_constrained_; ++c) {
    const mesh::Index v = constrained_vertices_[static_cast<size_t>(c)];
    worst = std::max(worst, std::abs(r_l_[c] - dk[v]));
  }
  return worst;
}

Eigen::VectorXd ProblemBuilder::edge_lengths(const Eigen::VectorXd& x) const {
  return x.head(layout_.num_edges) * scale_;
}

}  // namespace bdflat::variants
