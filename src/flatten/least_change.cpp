// Least-change flattening (least_change.h): Gauss–Newton with minimum-norm steps in log edge
// coordinates on the constrained curvature equations, a halving line search on ‖K − K0‖∞.
#include "flatten/least_change.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <utility>

#include "curvature/curvature.h"
#include "kernels/spd_factorization.h"

namespace bdflat::flatten {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kFlat:
      return "flat";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kSlow:
      return "slow";
    case Status::kNoDescent:
      return "no_descent";
    case Status::kFactorization:
      return "factorization_failed";
  }
  return "unknown";
}

bdflat::Status Settings::validate() const {
  auto bad = [](const std::string& m) {
    return make_error(ErrorCode::kInvalidArgument, "flatten.Settings: " + m);
  };
  if (!(tol_abs > 0.0) || !std::isfinite(tol_abs)) return bad("tol_abs must be finite and > 0");
  if (max_iterations < 0) return bad("max_iterations must be >= 0");
  if (max_halvings < 0 || max_halvings > 60) return bad("max_halvings must be in [0, 60]");
  if (!(max_ratio > 0.0 && max_ratio < 1.0)) return bad("max_ratio must be in (0, 1)");
  if (max_slow_steps < 1) return bad("max_slow_steps must be >= 1");
  return ok();
}

namespace {

using SparseMatrix = curvature::SparseMatrix;

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

bdflat::Status check_start(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  auto bad = [](const std::string& m) {
    return make_error(ErrorCode::kInvalidArgument, "least_change_flatten: " + m);
  };
  if (e.size() != topo.num_edges) return bad("e has the wrong size");
  if (auto st = curvature::check_metric(topo, e); !st) {
    return bad("the start is not a valid metric: " + st.error().message);
  }
  return ok();
}

}  // namespace

Expected<LeastChange> LeastChange::create(const mesh::Topology& topo,
                                          Eigen::VectorXd target_curvature,
                                          std::vector<uint8_t> constrained) {
  auto bad = [](const std::string& m) {
    return make_error(ErrorCode::kInvalidArgument, "least_change_flatten: " + m);
  };
  if (target_curvature.size() != topo.num_vertices) {
    return bad("target_curvature has the wrong size");
  }
  if (constrained.size() != static_cast<size_t>(topo.num_vertices)) {
    return bad("constrained has the wrong size");
  }
  LeastChange lc(topo);
  lc.target_ = std::move(target_curvature);
  lc.constrained_ = std::move(constrained);
  std::vector<Eigen::Triplet<double, int32_t>> sel;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto i = static_cast<size_t>(v);
    if (lc.constrained_[i] && topo.vertex_referenced[i]) {
      sel.emplace_back(static_cast<int32_t>(lc.rows_.size()), v, 1.0);
      lc.rows_.push_back(v);
    }
  }
  lc.select_.resize(static_cast<int32_t>(lc.rows_.size()), topo.num_vertices);
  lc.select_.setFromTriplets(sel.begin(), sel.end());
  return lc;
}

LeastChange::LeastChange(const mesh::Topology& topo) : topo_(&topo), jac_(topo) {}

double LeastChange::error(const Eigen::VectorXd& e) const {
  return curvature::max_curvature_error(*topo_, e, target_, constrained_);
}

Expected<Eigen::VectorXd> LeastChange::direction(const Eigen::VectorXd& e) {
  if (auto st = check_start(*topo_, e); !st) return st.error();
  return step_direction(e);
}

// δ = Ĵᵀ (Ĵ Ĵᵀ + β I)⁻¹ r at e (least_change.h); the first call analyzes the pattern.
Expected<Eigen::VectorXd> LeastChange::step_direction(const Eigen::VectorXd& e) {
  if (rows_.empty()) return Eigen::VectorXd(Eigen::VectorXd::Zero(e.size()));
  jac_.update(e);
  const SparseMatrix jhat = select_ * jac_.matrix() * e.asDiagonal();
  const SparseMatrix normal = jhat * jhat.transpose();
  const SparseMatrix upper = normal.triangularView<Eigen::Upper>();
  Eigen::VectorXd r(static_cast<Eigen::Index>(rows_.size()));
  for (size_t i = 0; i < rows_.size(); ++i) {
    r[static_cast<Eigen::Index>(i)] = target_[rows_[i]] - jac_.curvature()[rows_[i]];
  }
  const double beta = 1e-10 * std::max(upper.diagonal().mean(), 1e-300);
  kernels::FactorStatus fs = kernels::FactorStatus::kOk;
  for (const double shift : {beta, 1e4 * beta}) {
    if (!chol_.analyzed()) fs = chol_.analyze(upper);
    if (fs == kernels::FactorStatus::kOk) fs = chol_.factorize(upper, shift);
    if (fs == kernels::FactorStatus::kInvalidInput) {  // the pattern changed: analyze again
      fs = chol_.analyze(upper);
      if (fs == kernels::FactorStatus::kOk) fs = chol_.factorize(upper, shift);
    }
    if (fs != kernels::FactorStatus::kNotPositiveDefinite) break;
  }
  Eigen::VectorXd y;
  if (fs == kernels::FactorStatus::kOk) fs = chol_.solve(r, y);
  if (fs != kernels::FactorStatus::kOk) {
    return make_error(
        ErrorCode::kNumerical,
        std::string("least-change flattening: factorization of J J^T: ") + kernels::to_string(fs));
  }
  return Eigen::VectorXd(jhat.transpose() * y);
}

int32_t LeastChange::num_analyses() const noexcept { return chol_.num_analyses(); }

Expected<Eigen::VectorXd> least_change_direction(const mesh::Topology& topo,
                                                 const Eigen::VectorXd& e,
                                                 const Eigen::VectorXd& target_curvature,
                                                 const std::vector<uint8_t>& constrained) {
  auto lc = LeastChange::create(topo, target_curvature, constrained);
  if (!lc) return lc.error();
  return lc->direction(e);
}

Expected<Result> least_change_flatten(const mesh::Topology& topo,
                                      const Eigen::VectorXd& e_start,
                                      const Eigen::VectorXd& target_curvature,
                                      const std::vector<uint8_t>& constrained,
                                      const Settings& settings,
                                      const Admissible& admissible) {
  auto lc = LeastChange::create(topo, target_curvature, constrained);
  if (!lc) return lc.error();
  return lc->flatten(e_start, settings, admissible);
}

Expected<Result> LeastChange::flatten(const Eigen::VectorXd& e_start,
                                      const Settings& settings,
                                      const Admissible& admissible) {
  if (auto st = settings.validate(); !st) return st.error();
  if (auto st = check_start(*topo_, e_start); !st) return st.error();
  const mesh::Topology& topo = *topo_;
  Result res;
  res.e = e_start;
  res.error = error(res.e);
  res.errors.push_back(res.error);
  int32_t slow = 0;        // consecutive slow steps
  bool polishing = false;  // flat, going on to the rounding floor (Settings::polish_to_floor)
  auto flat = [&] {
    res.status = Status::kFlat;
    res.message = "error " + fmt(res.error) + " <= " + fmt(settings.tol_abs) + " after " +
                  std::to_string(res.iterations) + " steps";
  };
  for (;;) {
    if (res.error <= settings.tol_abs) {
      const size_t n = res.errors.size();
      const bool halved = n == 1 || res.errors[n - 1] <= 0.5 * res.errors[n - 2];
      if (!settings.polish_to_floor || !halved || res.error == 0.0 ||
          res.iterations >= settings.max_iterations) {
        flat();
        break;
      }
      polishing = true;
    }
    if (res.iterations >= settings.max_iterations) {
      res.status = Status::kMaxIterations;
      res.message = "error " + fmt(res.error) + " after max_iterations " +
                    std::to_string(settings.max_iterations);
      break;
    }
    auto delta = step_direction(res.e);
    if (!delta) {
      res.status = Status::kFactorization;
      res.message = delta.error().message;
      break;
    }
    std::optional<double> accepted;
    double step = 1.0;
    for (int32_t k = 0; k <= settings.max_halvings && !accepted; ++k, step *= 0.5) {
      const Eigen::VectorXd trial = res.e.array() * (step * delta->array()).exp();
      if (!curvature::check_metric(topo, trial) || (admissible && !admissible(trial))) continue;
      const double err = error(trial);
      if (err < res.error) {
        accepted = err;
        res.e = trial;
      }
    }
    if (!accepted && polishing) {  // at the floor: no step lowers the error any more
      flat();
      break;
    }
    if (!accepted) {
      res.status = Status::kNoDescent;
      res.message = "no step >= 2^-" + std::to_string(settings.max_halvings) +
                    " lowered the error " + fmt(res.error) + " (step " +
                    std::to_string(res.iterations + 1) + ")";
      break;
    }
    const double ratio = *accepted / res.error;
    res.error = *accepted;
    res.errors.push_back(res.error);
    ++res.iterations;
    slow = ratio > settings.max_ratio ? slow + 1 : 0;
    if (res.error > settings.tol_abs && slow >= settings.max_slow_steps) {
      res.status = Status::kSlow;
      res.message = std::to_string(slow) + " steps in a row each kept > " +
                    fmt(settings.max_ratio) + " of the error (step " +
                    std::to_string(res.iterations) + ": " + fmt(ratio) + ", " + fmt(res.error) +
                    " rad)";
      break;
    }
  }
  res.max_log_change = (res.e.array() / e_start.array()).log().abs().maxCoeff();
  return res;
}

}  // namespace bdflat::flatten
