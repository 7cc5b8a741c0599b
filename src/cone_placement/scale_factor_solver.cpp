// ScaleFactorSolver (scale_factor_solver.h): fixed-pattern Dirichlet masking of the
// cotangent Laplacian, one CHOLMOD analysis per mesh, capacitance updates for added cones.
#include "cone_placement/scale_factor_solver.h"

#include <Eigen/Dense>
#include <string>

#include "mesh/topology.h"

namespace bdflat::cone_placement {
namespace {

Error numerical(const std::string& what, kernels::FactorStatus s) {
  return make_error(ErrorCode::kNumerical,
                    "cone placement: " + what + " failed (" + kernels::to_string(s) + ")");
}

}  // namespace

Expected<ScaleFactorSolver> ScaleFactorSolver::create(const mesh::Topology& topo,
                                                      const SparseMatrix& laplacian,
                                                      const Eigen::VectorXd& vertex_area) {
  const Index n = topo.num_vertices;
  if (laplacian.rows() != n || laplacian.cols() != n || vertex_area.size() != n) {
    return make_error(ErrorCode::kInvalidArgument,
                      "cone placement: Laplacian / vertex areas do not match the mesh");
  }
  ScaleFactorSolver s;
  s.topo_ = &topo;
  s.laplacian_ = laplacian;
  s.area_ = vertex_area;
  s.component_ = mesh::vertex_components(topo);
  // Upper triangle of L with every diagonal entry stored (unreferenced vertices have
  // empty rows in L), so the Dirichlet masking never changes the pattern.
  std::vector<Eigen::Triplet<double, int32_t>> trip;
  trip.reserve(static_cast<size_t>(laplacian.nonZeros()) / 2 + static_cast<size_t>(n));
  for (Index c = 0; c < n; ++c) {
    trip.emplace_back(c, c, 0.0);
    for (SparseMatrix::InnerIterator it(laplacian, c); it; ++it) {
      if (it.row() <= c) trip.emplace_back(it.row(), c, it.value());
    }
  }
  s.system_.resize(n, n);
  s.system_.setFromTriplets(trip.begin(), trip.end());
  s.system_.makeCompressed();
  s.base_values_ = Eigen::Map<const Eigen::VectorXd>(s.system_.valuePtr(), s.system_.nonZeros());
  for (Index c = 0; c < n; ++c) {
    for (SparseMatrix::InnerIterator it(s.system_, c); it; ++it) {
      s.entry_row_.push_back(it.row());
      s.entry_col_.push_back(c);
    }
  }
  if (auto fs = s.factorization_.analyze(s.system_); fs != kernels::FactorStatus::kOk) {
    return numerical("analysis of the Laplacian", fs);
  }
  return s;
}

bool ScaleFactorSolver::component_pinned(Index v) const {
  const Index c = component_[static_cast<size_t>(v)];
  return c != mesh::kInvalid && pinned_[static_cast<size_t>(c)] != 0;
}

Status ScaleFactorSolver::reset(const std::vector<uint8_t>& dirichlet, const Eigen::VectorXd& b) {
  const Index n = topo_->num_vertices;
  const auto nc = static_cast<size_t>(topo_->num_components);
  std::vector<uint8_t> fixed(dirichlet);
  for (size_t v = 0; v < fixed.size(); ++v) fixed[v] |= topo_->vertex_referenced[v] == 0 ? 1 : 0;
  // A component without a Dirichlet vertex: pin its lowest vertex (gauge), project b.
  pinned_.assign(nc, 1);
  for (size_t v = 0; v < fixed.size(); ++v) {
    if (fixed[v] != 0 && component_[v] != mesh::kInvalid) {
      pinned_[static_cast<size_t>(component_[v])] = 0;
    }
  }
  std::vector<double> area_sum(nc, 0.0);
  projected_sum_.assign(nc, 0.0);
  std::vector<Index> pin(nc, mesh::kInvalid);
  for (Index v = 0; v < n; ++v) {
    const Index c = component_[static_cast<size_t>(v)];
    if (c == mesh::kInvalid || pinned_[static_cast<size_t>(c)] == 0) continue;
    projected_sum_[static_cast<size_t>(c)] += b[v];
    area_sum[static_cast<size_t>(c)] += area_[v];
    if (pin[static_cast<size_t>(c)] == mesh::kInvalid) pin[static_cast<size_t>(c)] = v;
  }
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  for (Index v = 0; v < n; ++v) {
    if (fixed[static_cast<size_t>(v)] != 0) continue;
    const auto c = static_cast<size_t>(component_[static_cast<size_t>(v)]);
    rhs[v] = b[v] - (pinned_[c] != 0 ? projected_sum_[c] * area_[v] / area_sum[c] : 0.0);
  }
  for (size_t c = 0; c < nc; ++c) {
    if (pin[c] != mesh::kInvalid) {
      fixed[static_cast<size_t>(pin[c])] = 1;
      rhs[pin[c]] = 0;
    }
  }
  double* val = system_.valuePtr();
  for (size_t k = 0; k < entry_row_.size(); ++k) {
    const auto r = static_cast<size_t>(entry_row_[k]), c = static_cast<size_t>(entry_col_[k]);
    val[k] = fixed[r] != 0 || fixed[c] != 0 ? (r == c ? 1.0 : 0.0)
                                            : base_values_[static_cast<Eigen::Index>(k)];
  }
  if (auto fs = factorization_.factorize(system_); fs != kernels::FactorStatus::kOk) {
    return numerical("factorization of the Laplacian", fs);
  }
  if (auto fs = factorization_.solve(rhs, u0_); fs != kernels::FactorStatus::kOk) {
    return numerical("Laplacian solve", fs);
  }
  // Gauge of pinned components: area-weighted mean zero.
  std::vector<double> mean(nc, 0.0);
  for (Index v = 0; v < n; ++v) {
    const Index c = component_[static_cast<size_t>(v)];
    if (c != mesh::kInvalid && pinned_[static_cast<size_t>(c)] != 0) {
      mean[static_cast<size_t>(c)] += area_[v] * u0_[v] / area_sum[static_cast<size_t>(c)];
    }
  }
  for (Index v = 0; v < n; ++v) {
    const Index c = component_[static_cast<size_t>(v)];
    if (c != mesh::kInvalid && pinned_[static_cast<size_t>(c)] != 0) {
      u0_[v] -= mean[static_cast<size_t>(c)];
    }
  }
  added_.clear();
  green_.resize(n, 0);
  u_ = u0_;
  return ok();
}

Status ScaleFactorSolver::add_dirichlet(Index v) {
  if (component_pinned(v) || topo_->vertex_referenced[static_cast<size_t>(v)] == 0) {
    return make_error(ErrorCode::kInternal,
                      "cone placement: vertex " + std::to_string(v) +
                          " added as Dirichlet in a component without a Dirichlet vertex");
  }
  Eigen::VectorXd e = Eigen::VectorXd::Zero(topo_->num_vertices), g;
  e[v] = 1;
  if (auto fs = factorization_.solve(e, g); fs != kernels::FactorStatus::kOk) {
    return numerical("Green's function solve", fs);
  }
  added_.push_back(v);
  green_.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(added_.size()));
  green_.col(green_.cols() - 1) = g;
  return update_solution();
}

// u = u0 + G α with G[A,:] α = −u0[A] (the capacitance system).
Status ScaleFactorSolver::update_solution() {
  const auto k = static_cast<Eigen::Index>(added_.size());
  Eigen::MatrixXd cap(k, k);
  Eigen::VectorXd rhs(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    cap.row(i) = green_.row(added_[static_cast<size_t>(i)]);
    rhs[i] = -u0_[added_[static_cast<size_t>(i)]];
  }
  Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (cap + cap.transpose()));
  if (llt.info() != Eigen::Success) {
    return make_error(ErrorCode::kNumerical,
                      "cone placement: capacitance matrix not positive definite");
  }
  u_ = u0_ + green_ * llt.solve(rhs);
  for (Index a : added_) u_[a] = 0;  // exact zero (the solve leaves ~1e-16)
  return ok();
}

}  // namespace bdflat::cone_placement
