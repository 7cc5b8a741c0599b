// ProblemBuilder blocks: the per-face cones of each variant [CLW16 §4.2, §8.1], the
// objective (linear, or the block quadratic of V3/V5 [§6.2.1, Eq. 10]), energy evaluation
// and the pattern helpers. Cone rows come from metric/triangle_metric.h (s = h − G l1).
#include <algorithm>
#include <cmath>
#include <limits>

#include "metric/triangle_metric.h"
#include "variants/builder_detail.h"
#include "variants/problem_builder.h"

namespace bdflat::variants {
namespace detail {

int32_t find_entry(const curvature::SparseMatrix& M, int32_t row, int32_t col) {
  const int32_t* begin = M.innerIndexPtr() + M.outerIndexPtr()[col];
  const int32_t* end = M.innerIndexPtr() + M.outerIndexPtr()[col + 1];
  const int32_t* it = std::lower_bound(begin, end, row);
  if (it == end || *it != row) return -1;
  return static_cast<int32_t>(it - M.innerIndexPtr());
}

void add_jacobian_pattern(const curvature::SparseMatrix& J,
                          const std::vector<mesh::Index>& constrained,
                          mesh::Index num_vertices,
                          int32_t stride,
                          int32_t u_col,
                          std::vector<Triplet>* trip) {
  std::vector<int32_t> slot(static_cast<size_t>(num_vertices), -1);
  for (size_t c = 0; c < constrained.size(); ++c) {
    slot[static_cast<size_t>(constrained[c])] = static_cast<int32_t>(c);
  }
  for (int32_t col = 0; col < J.outerSize(); ++col) {
    for (curvature::SparseMatrix::InnerIterator it(J, col); it; ++it) {
      const int32_t c = slot[static_cast<size_t>(it.row())];
      if (c < 0) continue;
      for (int32_t i = 0; i < stride; ++i) trip->emplace_back(stride * c + i, col, 1.0);
    }
  }
  if (u_col < 0) return;
  for (size_t c = 0; c < constrained.size(); ++c) {
    for (int32_t i = 0; i < stride; ++i) {
      trip->emplace_back(stride * static_cast<int32_t>(c) + i, u_col, -1.0);
    }
  }
}

}  // namespace detail

namespace {

// Writes one Q³ block: rows C.G on the face's edge columns, C.h, and an optional extra
// coefficient per row on a scalar column (col < 0: none).
struct ConeWriter {
  const mesh::Tri& edges;
  std::vector<detail::Triplet>* trip;
  std::vector<double>* h;
  int32_t* row;

  void put(const metric::ConeRows& C,
           const std::array<int32_t, 3>& col = {-1, -1, -1},
           const std::array<double, 3>& val = {0, 0, 0}) {
    for (int r = 0; r < 3; ++r) {
      for (int j = 0; j < 3; ++j)
        trip->emplace_back(*row + r, edges[static_cast<size_t>(j)], C.G[r][j]);
      if (col[static_cast<size_t>(r)] >= 0) {
        trip->emplace_back(*row + r, col[static_cast<size_t>(r)], val[static_cast<size_t>(r)]);
      }
      h->push_back(C.h[r]);
    }
    *row += 3;
  }
};

}  // namespace

void ProblemBuilder::add_face_cones(mesh::Index f,
                                    std::vector<detail::Triplet>* trip,
                                    std::vector<double>* h,
                                    int32_t* row) {
  const auto fs = static_cast<size_t>(f);
  const metric::LinearMetricMap& map = maps_[fs];
  const FaceBounds& fb = input_.bounds[fs];
  ConeWriter w{topo_->face_edges[fs], trip, h, row};
  auto tag = [&](ConeKind k) {
    tags_.push_back({k, f, *row});
    problem_.cones.soc.push_back(3);
  };
  const Variant v = settings_.variant;
  if (v == Variant::kV1) {
    tag(ConeKind::kTauUpper);  // (t − A, 2η): σa² ≤ t
    w.put(metric::sigma_a_cone(map, 0.0), {layout_.t, -1, -1}, {-1.0, 0, 0});
    tag(ConeKind::kTauLower);  // (A − y, 2η): σb² ≥ y
    w.put(metric::sigma_b_cone(map, 0.0), {layout_.y, -1, -1}, {1.0, 0, 0});
  } else if (v == Variant::kV4) {
    metric::ConeRows C = metric::validity_cone(map);
    C.G[0] = {0.0, 0.0, 0.0};  // (t, 2η): 2|η| ≤ t
    tag(ConeKind::kEtaUpper);
    w.put(C, {layout_.t, -1, -1}, {-1.0, 0, 0});
  } else if (v == Variant::kV2) {
    const int32_t a = layout_.face_aux + 3 * f;
    tag(ConeKind::kAuxSigmaA);  // (a_f − A, 2η): σa² ≤ a_f
    w.put(metric::sigma_a_cone(map, 0.0), {a, -1, -1}, {-1.0, 0, 0});
    tag(ConeKind::kAuxSigmaB);  // (A − y_f, 2η): σb² ≥ y_f
    w.put(metric::sigma_b_cone(map, 0.0), {a + 1, -1, -1}, {1.0, 0, 0});
    tag(ConeKind::kHyperbolic);  // (b_f + y_f, b_f − y_f, 2): b_f ≥ 1/y_f ≥ 1/σb²
    metric::ConeRows C{};
    C.h = {0.0, 0.0, 2.0};
    trip->emplace_back(*row, a + 2, -1.0);
    trip->emplace_back(*row + 1, a + 2, -1.0);
    trip->emplace_back(*row, a + 1, -1.0);
    trip->emplace_back(*row + 1, a + 1, 1.0);
    h->insert(h->end(), C.h.begin(), C.h.end());
    *row += 3;
  }
  // User / default bounds [Eq. 6-8]; V2 carries Ca and Cb as linear rows on a_f, y_f.
  if (v != Variant::kV2 && fb.has_sigma_a()) {
    tag(ConeKind::kBoundSigmaA);
    w.put(metric::sigma_a_cone(map, fb.max_sigma_a_sq));
  }
  if (v != Variant::kV2 && fb.has_sigma_b()) {
    tag(ConeKind::kBoundSigmaB);
    w.put(metric::sigma_b_cone(map, fb.min_sigma_b_sq));
  }
  if (fb.has_k()) {
    tag(ConeKind::kBoundK);
    w.put(metric::conformal_cone(map, fb.max_k_sq));
  }
}

void ProblemBuilder::add_objective() {
  const int32_t n = layout_.num_variables;
  problem_.q = Eigen::VectorXd::Zero(n);
  problem_.objective_offset = 0.0;
  std::vector<detail::Triplet> ptrip;
  const Variant v = settings_.variant;
  if (v == Variant::kV1) problem_.q[layout_.t] = 1.0;  // E = t = max τ_i
  if (v == Variant::kV4) problem_.q[layout_.t] = 0.5;  // E = t/2 = max |η_i|
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const double wf = weights_[fs];
    if (v == Variant::kV2) {  // E = Σ w_f (a_f + b_f) ≥ Σ w_f β_f
      problem_.q[layout_.face_aux + 3 * f] = wf;
      problem_.q[layout_.face_aux + 3 * f + 2] = wf;
      continue;
    }
    if (v != Variant::kV3 && v != Variant::kV5) continue;
    // V3: E_f = 2w((α·x − 1)² + 4(ρ·x)² + 4(ι·x)²)   [§6.2.1]
    // V5: E_f = w((α·x − A0)² + 4(ρ·x − R0)² + 4(ι·x − I0)²)   [Eq. 10]
    // ½xᵀPx + qᵀx + c with P_f = 2c_f(ααᵀ + 4ρρᵀ + 4ιιᵀ), c_f = 2w (V3) or w (V5).
    const metric::LinearMetricMap& m = maps_[fs];
    const mesh::Tri& e = topo_->face_edges[fs];
    metric::MetricCoords ref{1.0, 0.0, 0.0};
    if (v == Variant::kV5) ref = input_.reference[fs];
    const double c = (v == Variant::kV3 ? 2.0 : 1.0) * wf;
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        const int32_t ej = e[static_cast<size_t>(j)], ek = e[static_cast<size_t>(k)];
        if (ej > ek) continue;
        const double pjk =
            2.0 * c * (m.A[j] * m.A[k] + 4.0 * m.re[j] * m.re[k] + 4.0 * m.im[j] * m.im[k]);
        ptrip.emplace_back(ej, ek, pjk);
      }
      problem_.q[e[static_cast<size_t>(j)]] -=
          2.0 * c * (ref.A * m.A[j] + 4.0 * ref.re * m.re[j] + 4.0 * ref.im * m.im[j]);
    }
    problem_.objective_offset +=
        c * (ref.A * ref.A + 4.0 * ref.re * ref.re + 4.0 * ref.im * ref.im);
  }
  if (settings_.proximal_weight > 0) {  // the pattern of the proximal term
    for (int32_t e = 0; e < layout_.num_edges; ++e) ptrip.emplace_back(e, e, 0.0);
  }
  problem_.P.resize(n, n);
  problem_.P.setFromTriplets(ptrip.begin(), ptrip.end());
  problem_.P.makeCompressed();
}

double ProblemBuilder::energy(const Eigen::VectorXd& e) const {
  const Eigen::VectorXd x = e / scale_;
  const Variant v = settings_.variant;
  double E = 0.0;
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const metric::Distortion d =
        metric::distortion(maps_[fs], curvature::face_squared_lengths(*topo_, x, f));
    if (!d.valid) return std::numeric_limits<double>::infinity();
    const double w = weights_[fs];
    switch (v) {
      case Variant::kV1:
        E = std::max(E, d.tau);
        break;
      case Variant::kV2:
        E += w * d.beta;
        break;
      case Variant::kV3:
        E += w * d.e_gl;
        break;
      case Variant::kV4:
        E = std::max(E, d.eta_abs);
        break;
      case Variant::kV5: {
        const metric::MetricCoords& r = input_.reference[fs];
        E += w * ((d.A - r.A) * (d.A - r.A) +
                  4.0 * ((d.re - r.re) * (d.re - r.re) + (d.im - r.im) * (d.im - r.im)));
        break;
      }
    }
  }
  return E;
}

double ProblemBuilder::max_bound_violation(const Eigen::VectorXd& e) const {
  const Eigen::VectorXd x = e / scale_;
  double worst = -std::numeric_limits<double>::infinity();
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const metric::Distortion d =
        metric::distortion(maps_[fs], curvature::face_squared_lengths(*topo_, x, f));
    if (!d.valid) return std::numeric_limits<double>::infinity();
    const FaceBounds& b = input_.bounds[fs];
    if (b.has_sigma_a())
      worst = std::max(worst, (d.sigma_a_sq - b.max_sigma_a_sq) / b.max_sigma_a_sq);
    if (b.has_sigma_b())
      worst = std::max(worst, (b.min_sigma_b_sq - d.sigma_b_sq) / b.min_sigma_b_sq);
    if (b.has_k()) worst = std::max(worst, (d.K * d.K - b.max_k_sq) / b.max_k_sq);
  }
  return worst;
}

std::pair<double, double> ProblemBuilder::feasible_scale_range(const Eigen::VectorXd& e) const {
  const Eigen::VectorXd x = e / scale_;
  double lo = 0.0, hi = std::numeric_limits<double>::infinity();
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const metric::Distortion d =
        metric::distortion(maps_[fs], curvature::face_squared_lengths(*topo_, x, f));
    if (!d.valid) return {1.0, 0.0};
    const FaceBounds& b = input_.bounds[fs];
    if (b.has_sigma_b()) lo = std::max(lo, b.min_sigma_b_sq / d.sigma_b_sq);
    if (b.has_sigma_a()) hi = std::min(hi, b.max_sigma_a_sq / d.sigma_a_sq);
  }
  return {lo, hi};
}

double ProblemBuilder::best_uniform_scale(const Eigen::VectorXd& e) const {
  const auto [lo, hi] = feasible_scale_range(e);
  if (!(lo <= hi)) return 1.0;
  double a = std::log(std::max(lo, 1e-6)), b = std::log(std::min(hi, 1e6));
  if (!(a <= b)) return std::clamp(1.0, lo, hi);
  auto f = [&](double z) { return energy(std::exp(z) * e); };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);  // golden section: 50 steps shrink by 3.6e-11
  double c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  for (int32_t it = 0; it < 50; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - g * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + g * (b - a);
      fd = f(d);
    }
  }
  const double z = 0.5 * (a + b);
  const bool inside_one = lo <= 1.0 && 1.0 <= hi;
  if (inside_one && !(f(z) < energy(e))) return 1.0;
  return std::clamp(std::exp(z), lo, hi);  // exp(log lo) may round below lo
}

Status ProblemBuilder::set_step_weights(double proximal_weight, double lambda_residual_floor) {
  BuilderSettings next = settings_;
  next.proximal_weight = prox_slots_.empty() ? settings_.proximal_weight : proximal_weight;
  next.lambda_residual_floor = lambda_residual_floor;
  if (auto st = next.validate(); !st) return st;
  settings_ = next;
  return ok();
}

Eigen::VectorXd ProblemBuilder::point_at(const Eigen::VectorXd& e) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout_.num_variables);
  x.head(layout_.num_edges) = e / scale_;
  double tau = 0.0, eta = 0.0;
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const metric::Distortion d =
        metric::distortion(maps_[fs], curvature::face_squared_lengths(*topo_, x, f));
    tau = std::max(tau, d.tau);
    eta = std::max(eta, d.eta_abs);
    if (layout_.face_aux >= 0) {
      x[layout_.face_aux + 3 * f] = d.sigma_a_sq;
      x[layout_.face_aux + 3 * f + 1] = d.sigma_b_sq;
      x[layout_.face_aux + 3 * f + 2] = 1.0 / d.sigma_b_sq;
    }
  }
  if (settings_.variant == Variant::kV1) {
    x[layout_.t] = tau;
    x[layout_.y] = 1.0 / tau;
  }
  if (settings_.variant == Variant::kV4) x[layout_.t] = 2.0 * eta;
  if (layout_.s >= 0) x[layout_.s] = 1.0;  // min_change: no rescale, d = 0
  return x;
}

}  // namespace bdflat::variants
