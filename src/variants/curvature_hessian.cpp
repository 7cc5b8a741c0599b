// The second-order term of the SCP subproblem (BuilderSettings::curvature_hessian, ours):
//   ½ w (x − x_l)ᵀ H₊ (x − x_l),  H = Σ_v y_v ∇²K_v(x_l),  K_v = flat_v − Σ_{corners at v} α,
// so per face f with corners k at vertices v(f, k): H_f = −Σ_k y_{v(f,k)} ∇²α_k (3×3 in its
// edges' x), each projected onto the PSD cone. In the conic form min ½xᵀPx + qᵀx + c this is
//   P += H₊,  q −= H₊ x_l,  c += ½ x_lᵀ H₊ x_l.
// The angles are scale invariant, so their Hessian in x = e / scale is the one in e at x.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <utility>
#include <vector>

#include "kernels/parallel_for.h"
#include "metric/angles.h"
#include "variants/builder_detail.h"
#include "variants/problem_builder.h"

namespace bdflat::variants {

void ProblemBuilder::add_curvature_hessian_pattern(std::vector<detail::Triplet>* ptrip) const {
  if (!(settings_.curvature_hessian > 0) || num_constrained_ == 0) return;
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const mesh::Tri& e = topo_->face_edges[static_cast<size_t>(f)];
    for (int j = 0; j < 3; ++j) {
      for (int m = 0; m < 3; ++m) {
        const int32_t ej = e[static_cast<size_t>(j)], em = e[static_cast<size_t>(m)];
        if (ej <= em) ptrip->emplace_back(ej, em, 0.0);
      }
    }
  }
}

void ProblemBuilder::map_curvature_hessian() {
  hess_slots_.clear();
  constrained_index_.clear();
  if (!(settings_.curvature_hessian > 0) || num_constrained_ == 0) return;
  hess_slots_.resize(9 * static_cast<size_t>(topo_->num_faces));
  for (mesh::Index f = 0; f < topo_->num_faces; ++f) {
    const mesh::Tri& e = topo_->face_edges[static_cast<size_t>(f)];
    for (int j = 0; j < 3; ++j) {
      for (int m = 0; m < 3; ++m) {
        const int32_t ej = e[static_cast<size_t>(j)], em = e[static_cast<size_t>(m)];
        hess_slots_[9 * static_cast<size_t>(f) + static_cast<size_t>(3 * j + m)] =
            detail::find_entry(problem_.P, std::min(ej, em), std::max(ej, em));
      }
    }
  }
  constrained_index_.assign(static_cast<size_t>(topo_->num_vertices), -1);
  for (int32_t c = 0; c < num_constrained_; ++c) {
    constrained_index_[static_cast<size_t>(constrained_vertices_[static_cast<size_t>(c)])] = c;
  }
}

Eigen::VectorXd ProblemBuilder::curvature_multipliers(const Eigen::VectorXd& z) const {
  if (layout_.u < 0 || z.size() < 2 * num_constrained_) return {};
  Eigen::VectorXd y(num_constrained_);
  for (int32_t c = 0; c < num_constrained_; ++c) y[c] = z[2 * c] - z[2 * c + 1];
  return y;
}

Status ProblemBuilder::set_curvature_multipliers(Eigen::VectorXd y) {
  if (y.size() != 0 && y.size() != num_constrained_) {
    return make_error(ErrorCode::kInvalidArgument,
                      "set_curvature_multipliers: one multiplier per constrained vertex");
  }
  if (!y.allFinite()) {
    return make_error(ErrorCode::kInvalidArgument, "set_curvature_multipliers: not finite");
  }
  curv_y_ = std::move(y);
  return ok();
}

void ProblemBuilder::write_curvature_hessian() {
  if (curv_y_.size() != num_constrained_ || num_constrained_ == 0) return;
  const mesh::Topology& topo = *topo_;
  const double w = settings_.curvature_hessian;
  // Per face in parallel into face-owned blocks, then a serial scatter in face order (the
  // values are bit-identical at any thread count).
  std::vector<Eigen::Matrix3d> blocks(static_cast<size_t>(topo.num_faces));
  kernels::parallel_for(topo.num_faces, [&](int64_t fi) {
    const auto f = static_cast<size_t>(fi);
    const mesh::Tri& t = topo.faces[f];
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    bool any = false;
    const metric::AngleHessians ah = metric::angle_hessians(
        curvature::face_squared_lengths(topo, x_l_, static_cast<mesh::Index>(fi)));
    for (int k = 0; k < 3; ++k) {
      const int32_t c = constrained_index_[static_cast<size_t>(t[static_cast<size_t>(k)])];
      if (c < 0 || curv_y_[c] == 0.0) continue;
      any = true;
      for (int j = 0; j < 3; ++j) {
        for (int m = 0; m < 3; ++m) h(j, m) -= curv_y_[c] * ah[k][j][m];
      }
    }
    if (!any) {
      blocks[f].setZero();
      return;
    }
    h = 0.5 * (h + h.transpose()).eval();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(h);
    const Eigen::Vector3d lam = eig.eigenvalues().cwiseMax(0.0);
    blocks[f] = w * eig.eigenvectors() * lam.asDiagonal() * eig.eigenvectors().transpose();
  });
  double* pv = problem_.P.valuePtr();
  double offset = 0.0;
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const auto fs = static_cast<size_t>(f);
    const Eigen::Matrix3d& h = blocks[fs];
    const mesh::Tri& e = topo.face_edges[fs];
    Eigen::Vector3d xl;
    for (int j = 0; j < 3; ++j) xl[j] = x_l_[e[static_cast<size_t>(j)]];
    const Eigen::Vector3d hx = h * xl;
    for (int j = 0; j < 3; ++j) {
      problem_.q[e[static_cast<size_t>(j)]] -= hx[j];
      for (int m = j; m < 3; ++m)
        pv[hess_slots_[9 * fs + static_cast<size_t>(3 * j + m)]] += h(j, m);
    }
    offset += 0.5 * xl.dot(hx);
  }
  problem_.objective_offset += offset;
}

}  // namespace bdflat::variants
