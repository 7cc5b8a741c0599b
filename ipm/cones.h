// Cones of the problem: K = R+^l x Q^{n1} x ... x Q^{nk}, Q^n = {(u0, u1) : u0 >= ||u1||}.
// Membership, step to the boundary, Jordan algebra (u o v, inverse product), and the
// Nesterov-Todd scaling W in closed form [Vandenberghe 2010, CVXOPT notes §4; ECOS]:
// for s, z in int K, W is symmetric, W z = W^{-1} s = lambda (so s = W^2 z), per SOC
//   W = eta [[a, q'], [q, I + q q'/(1 + a)]],  W^{-1} = (1/eta) J (W/eta) J,  wb = (a, q),
//   J = diag(1, -1, ..., -1)  (W/eta is the Lorentz boost with W^2/eta^2 = 2 wb wb' - J),
//   eta = (s'Js / z'Jz)^{1/4},  wb = (sb + J zb) / (2 gamma),  gamma = sqrt((1 + sb'zb)/2),
// with sb = s/sqrt(s'Js), zb = z/sqrt(z'Jz); per orthant row W = sqrt(s/z).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "ipm/problem.h"

namespace bdflat::ipm {

// The move of one Jordan eigenvalue l into [lo, hi], shortened to -hi from above [Gondzio 1996]
// (used per cone by ConeSet::spectral_correction and for the tau-kappa pair).
inline double spectral_move(double l, double lo, double hi) {
  return std::max(std::clamp(l, lo, hi) - l, -hi);
}

class ConeSet {
 public:
  ConeSet() = default;
  explicit ConeSet(const ConeDims& dims);

  [[nodiscard]] int32_t rows() const noexcept { return m_; }
  [[nodiscard]] int32_t nonneg() const noexcept { return l_; }
  [[nodiscard]] int32_t num_soc() const noexcept { return static_cast<int32_t>(dim_.size()); }
  [[nodiscard]] int32_t soc_offset(int32_t k) const { return off_[static_cast<size_t>(k)]; }
  [[nodiscard]] int32_t soc_dim(int32_t k) const { return dim_[static_cast<size_t>(k)]; }
  // Barrier degree nu = l + number of SOCs.
  [[nodiscard]] int32_t degree() const noexcept { return l_ + num_soc(); }

  // min over blocks of (u_i) and (u0 - ||u1||): > 0 iff u in int K.
  [[nodiscard]] double min_margin(const Eigen::VectorXd& u) const;
  // Largest alpha in [0, alpha_max] with u + alpha du in K (u in int K); alpha_max may be inf.
  [[nodiscard]] double max_step(const Eigen::VectorXd& u,
                                const Eigen::VectorXd& du,
                                double alpha_max) const;
  // Smallest t with u + t e in K (e = identity: 1 per orthant row, (1, 0, .., 0) per SOC),
  // i.e. -min over blocks of the margin; used to shift the initial point inside.
  void add_identity(Eigen::VectorXd& u, double t) const;
  // w = u o v (Jordan product).
  void product(const Eigen::VectorXd& u, const Eigen::VectorXd& v, Eigen::VectorXd& w) const;
  // Per block, with the Jordan spectral decomposition v = sum_i l_i c_i (orthant row: l = v;
  // SOC: l = v0 +- ||v1||, c = (1, +-v1/||v1||)/2): d = sum_i spectral_move(l_i, lo, hi) c_i.
  void spectral_correction(const Eigen::VectorXd& v,
                           double lo,
                           double hi,
                           Eigen::VectorXd& d) const;
  // w = u \ v, the solution of u o w = v (u in int K).
  void inverse_product(const Eigen::VectorXd& u,
                       const Eigen::VectorXd& v,
                       Eigen::VectorXd& w) const;

 private:
  int32_t l_ = 0, m_ = 0;
  std::vector<int32_t> off_, dim_;
};

// Operands of the fused W^{+-2} pass out = W^{+-2} (v - sub) + (add - less) over all K.rows()
// rows; sub, add and less may be null (0). out must not alias sub, add or less; it may alias v
// only when sub is null.
struct W2Operands {
  const double* v;
  const double* sub;
  const double* add;
  const double* less;
  double* out;
};

// NT scaling of all cones at (s, z).
struct NtScaling {
  Eigen::VectorXd lambda;   // W z = W^{-1} s
  Eigen::VectorXd w;        // orthant rows: sqrt(s/z); SOC rows: wb (unit in J-norm)
  std::vector<double> eta;  // per SOC

  // Returns false if s or z is not in int K (then the scaling is unusable).
  [[nodiscard]] bool compute(const ConeSet& K, const Eigen::VectorXd& s, const Eigen::VectorXd& z);
  // out = W v, W^{-1} v, W^2 v, W^{-2} v (W symmetric).
  void apply_w(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  void apply_winv(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  void apply_w2(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  void apply_winv2(const ConeSet& K, const Eigen::VectorXd& v, Eigen::VectorXd& out) const;
  // The fused forms (see W2Operands): one pass instead of a product and two or three vector
  // operations with temporaries (the KKT solves' dz and refinement residual).
  void apply_w2(const ConeSet& K, const W2Operands& a) const;
  // out = (l + a W^{-1} ds) o (l + a W dz) with l = lambda, or l = 0 when with_lambda is false
  // (the Mehrotra term and the corrector's trial products), in one pass.
  void scaled_product(const ConeSet& K,
                      bool with_lambda,
                      double a,
                      const Eigen::VectorXd& ds,
                      const Eigen::VectorXd& dz,
                      Eigen::VectorXd& out) const;
  // out = -W (W v + t) in one pass (the s part of a Newton direction); out must not alias v or t.
  void apply_ds(const ConeSet& K,
                const Eigen::VectorXd& v,
                const Eigen::VectorXd& t,
                Eigen::VectorXd& out) const;
  void apply_winv2(const ConeSet& K, const W2Operands& a) const;
  // W^{-1} of SOC k applied to the n x c column-major block X (in place).
  void soc_winv_block(const ConeSet& K, int32_t k, double* X, int32_t cols) const;
};

}  // namespace bdflat::ipm
