// CETM Newton solver [SSP08 §3; CLW16 §8.2]: minimize the convex energy F(u) (cetm_energy.cpp)
// over the log scale factors of the targeted vertices. Each iteration: angle sums →
// gradient g = Θ − Σα → Hessian L (cotangent Laplacian, fixed pattern, CHOLMOD analysis
// done once) → δ = −L⁻¹g → backtracking on s (Armijo on F; near convergence, where F is
// flat to rounding, a step that lowers the max angle error is accepted instead).
#include "cetm/cetm.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "curvature/curvature.h"
#include "kernels/spd_factorization.h"
#include "mesh/topology.h"
#include "metric/angles.h"

namespace bdflat::cetm {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kConverged:
      return "converged";
    case Status::kMaxIterations:
      return "max iterations";
    case Status::kLineSearchFailed:
      return "line search failed";
    case Status::kTriangleInequality:
      return "triangle inequality";
    case Status::kFactorizationFailed:
      return "factorization failed";
    case Status::kStopped:
      return "stopped";
  }
  return "unknown";
}

bdflat::Status Settings::validate() const {
  auto bad = [](const char* what) {
    return make_error(ErrorCode::kInvalidArgument, std::string("cetm::Settings: ") + what);
  };
  if (max_iterations < 0) return bad("max_iterations must be >= 0");
  if (!(tol_angle_abs > 0.0)) return bad("tol_angle_abs must be > 0");
  if (!(tol_angle_floor >= 0.0) || !std::isfinite(tol_angle_floor)) {
    return bad("tol_angle_floor must be >= 0 and finite");
  }
  if (!(armijo > 0.0 && armijo < 0.5)) return bad("armijo must be in (0, 0.5)");
  if (!(step_shrink > 0.0 && step_shrink < 1.0)) return bad("step_shrink must be in (0, 1)");
  if (max_backtracks < 1) return bad("max_backtracks must be >= 1");
  if (!(min_step > 0.0 && min_step <= 1.0)) return bad("min_step must be in (0, 1]");
  return ok();
}

namespace {

using mesh::Index;
using SparseMatrix = kernels::SparseMatrix;
using Result = bdflat::Status;  // setup outcome (bad input); cetm::Status is the solver's

struct Problem {
  const mesh::Topology* topo = nullptr;
  Eigen::VectorXd e0, theta;
  std::vector<Index> var;  // per vertex: unknown index, or −1 (free / pinned / unreferenced)
  std::vector<uint8_t> targeted;
  std::vector<double> allowance;  // per vertex: error floor (GB residual at the gauge pin)
  double gb_residual = 0.0;       // max over fully targeted components
  Index num_var = 0;
  SparseMatrix upper;            // Hessian, upper triangle, fixed pattern
  std::vector<int32_t> scatter;  // per face, per edge m: slots (a,a), (b,b), (a,b); −1 = none
};

Result check_inputs(const mesh::Topology& topo,
                    const Eigen::VectorXd& e0,
                    const Eigen::VectorXd& theta,
                    const Settings& settings) {
  if (Result s = settings.validate(); !s) return s;
  if (theta.size() != topo.num_vertices) {
    return make_error(ErrorCode::kInvalidArgument,
                      "cetm: " + std::to_string(theta.size()) + " targets for " +
                          std::to_string(topo.num_vertices) + " vertices");
  }
  return curvature::check_metric(topo, e0);
}

// Unknowns and gauge pins; Gauss–Bonnet for fully targeted components.
Result choose_unknowns(Problem& p) {
  const mesh::Topology& topo = *p.topo;
  const std::vector<Index> comp = mesh::vertex_components(topo);
  const Eigen::VectorXd flat = curvature::flat_angle_sums(topo);
  const size_t nc = static_cast<size_t>(topo.num_components);
  std::vector<uint8_t> has_free(nc, 0);
  std::vector<double> curvature_sum(nc, 0.0);
  std::vector<Index> pin(nc, mesh::kInvalid), count(nc, 0);
  p.targeted.assign(static_cast<size_t>(topo.num_vertices), 0);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (comp[static_cast<size_t>(v)] == mesh::kInvalid) continue;
    const size_t c = static_cast<size_t>(comp[static_cast<size_t>(v)]);
    ++count[c];
    if (std::isnan(p.theta[v])) {
      has_free[c] = 1;
      continue;
    }
    p.targeted[static_cast<size_t>(v)] = 1;
    curvature_sum[c] += flat[v] - p.theta[v];
    if (pin[c] == mesh::kInvalid) pin[c] = v;
  }
  for (size_t c = 0; c < nc; ++c) {
    if (has_free[c]) continue;
    const double expect = 2.0 * std::numbers::pi * topo.component_euler[c];
    if (std::abs(curvature_sum[c] - expect) > 1e-9 * (1.0 + count[c])) {
      return make_error(ErrorCode::kInvalidCones,
                        "cetm: component " + std::to_string(c) +
                            " violates Gauss-Bonnet: sum of target curvatures " +
                            std::to_string(curvature_sum[c]) +
                            " != 2*pi*chi = " + std::to_string(expect));
    }
  }
  p.var.assign(static_cast<size_t>(topo.num_vertices), -1);
  p.allowance.assign(static_cast<size_t>(topo.num_vertices), 0.0);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    if (!p.targeted[static_cast<size_t>(v)]) continue;
    const size_t c = static_cast<size_t>(comp[static_cast<size_t>(v)]);
    if (!has_free[c] && pin[c] == v) {
      // Gauge: the pin's error is minus the sum of the others' plus the Gauss–Bonnet
      // residual of the targets, so it cannot go below that residual.
      const double r =
          std::abs(curvature_sum[c] - 2.0 * std::numbers::pi * topo.component_euler[c]);
      p.allowance[static_cast<size_t>(v)] = r;
      p.gb_residual = std::max(p.gb_residual, r);
      continue;
    }
    p.var[static_cast<size_t>(v)] = p.num_var++;
  }
  return ok();
}

void build_pattern(Problem& p) {
  const mesh::Topology& topo = *p.topo;
  using Triplet = Eigen::Triplet<double, int32_t>;
  std::vector<Triplet> trip;
  trip.reserve(static_cast<size_t>(p.num_var) + static_cast<size_t>(topo.num_edges));
  for (Index i = 0; i < p.num_var; ++i) trip.emplace_back(i, i, 0.0);
  for (Index ed = 0; ed < topo.num_edges; ++ed) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(ed)];
    const Index a = p.var[static_cast<size_t>(ev[0])], b = p.var[static_cast<size_t>(ev[1])];
    if (a >= 0 && b >= 0) trip.emplace_back(std::min(a, b), std::max(a, b), 0.0);
  }
  p.upper.resize(p.num_var, p.num_var);
  p.upper.setFromTriplets(trip.begin(), trip.end());
  p.upper.makeCompressed();
  auto slot = [&](Index r, Index c) -> int32_t {
    if (r < 0 || c < 0) return -1;
    if (r > c) std::swap(r, c);
    const int32_t* in = p.upper.innerIndexPtr();
    const int32_t* b = in + p.upper.outerIndexPtr()[c];
    const int32_t* e = in + p.upper.outerIndexPtr()[c + 1];
    return static_cast<int32_t>(std::lower_bound(b, e, r) - in);
  };
  p.scatter.resize(9 * static_cast<size_t>(topo.num_faces));
  for (Index f = 0; f < topo.num_faces; ++f) {
    const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
    for (int m = 0; m < 3; ++m) {
      const Index a = p.var[static_cast<size_t>(t[(m + 1) % 3])];
      const Index b = p.var[static_cast<size_t>(t[(m + 2) % 3])];
      int32_t* s = p.scatter.data() + 9 * static_cast<size_t>(f) + static_cast<size_t>(3 * m);
      s[0] = slot(a, a);
      s[1] = slot(b, b);
      s[2] = slot(a, b);
    }
  }
}

// Hessian L: per face and edge m (opposite corner m, endpoints a, b), w = ½ cot α_m,
// L_aa += w, L_bb += w, L_ab −= w [SSP08 §3.2].
void assemble_hessian(Problem& p, const Eigen::VectorXd& e) {
  double* val = p.upper.valuePtr();
  std::fill(val, val + p.upper.nonZeros(), 0.0);
  for (Index f = 0; f < p.topo->num_faces; ++f) {
    const auto cot = metric::corner_cotangents(curvature::face_squared_lengths(*p.topo, e, f));
    const int32_t* s = p.scatter.data() + 9 * static_cast<size_t>(f);
    for (int m = 0; m < 3; ++m) {
      const double w = 0.5 * cot[m];
      const int32_t* sm = s + 3 * static_cast<ptrdiff_t>(m);  // slots aa, bb, ab of edge m
      if (sm[0] >= 0) val[sm[0]] += w;
      if (sm[1] >= 0) val[sm[1]] += w;
      if (sm[2] >= 0) val[sm[2]] -= w;
    }
  }
}

Index invalid_faces(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  Index n = 0;
  for (Index f = 0; f < topo.num_faces; ++f) {
    n += !metric::is_valid_triangle(curvature::face_squared_lengths(topo, e, f));
  }
  return n;
}

// Gradient Θ − Σα at every vertex (0 where not targeted). Returns the error used by the
// stopping rule, max_v (|g_v| − allowance_v)⁺; *raw (if given) receives max_v |g_v|.
double gradient(const Problem& p,
                const Eigen::VectorXd& e,
                Eigen::VectorXd& g,
                double* raw = nullptr) {
  g = p.theta - curvature::angle_sums(*p.topo, e);
  double err = 0.0, err_raw = 0.0;
  for (Index v = 0; v < p.topo->num_vertices; ++v) {
    if (!p.targeted[static_cast<size_t>(v)]) {
      g[v] = 0.0;
    } else {
      err_raw = std::max(err_raw, std::abs(g[v]));
      const double a = p.allowance.empty() ? 0.0 : p.allowance[static_cast<size_t>(v)];
      err = std::max(err, std::abs(g[v]) - a);
    }
  }
  if (raw != nullptr) *raw = err_raw;
  return err;
}

}  // namespace

namespace {

struct LineSearchResult {
  bool accepted = false;
  bool only_invalid = true;       // every rejected trial broke a triangle inequality
  Index broken_at_full_step = 0;  // faces violating the triangle inequality at s = 1
  double step = 0.0;
  int backtracks = 0;
};

// Backtracking on s ∈ {1, ρ, ρ², ...}: accept u + sδ if the metric is valid and either
// F decreases by the Armijo amount, or F does not increase beyond rounding and the max
// angle error decreases (F is flat to rounding near the optimum, where Armijo is noise).
LineSearchResult line_search(const Problem& p,
                             const Settings& st,
                             Eigen::VectorXd& u,
                             const Eigen::VectorXd& delta,
                             double F,
                             double slope,
                             double err,
                             double& f_new) {
  LineSearchResult r;
  double s = 1.0;
  Eigen::VectorXd g;
  for (int b = 0; b <= st.max_backtracks && s >= st.min_step; ++b, s *= st.step_shrink) {
    const Eigen::VectorXd u_trial = u + s * delta;
    const Eigen::VectorXd e = scaled_metric(*p.topo, p.e0, u_trial);
    const Index broken = invalid_faces(*p.topo, e);
    if (b == 0) r.broken_at_full_step = broken;
    if (broken > 0) continue;
    r.only_invalid = false;
    const double f_trial = energy(*p.topo, p.e0, u_trial, p.theta);
    const double noise = 1e-12 * (1.0 + std::abs(F));
    const bool armijo = f_trial <= F + st.armijo * s * slope;
    const bool flat = f_trial <= F + noise && gradient(p, e, g) < err;
    if (armijo || flat) {
      u = u_trial;
      f_new = f_trial;
      r.accepted = true;
      r.step = s;
      r.backtracks = b;
      return r;
    }
  }
  r.backtracks = st.max_backtracks;
  return r;
}

}  // namespace

Eigen::VectorXd energy_gradient(const mesh::Topology& topo,
                                const Eigen::VectorXd& e0,
                                const Eigen::VectorXd& u,
                                const Eigen::VectorXd& target_angle_sums) {
  Problem p;
  p.topo = &topo;
  p.theta = target_angle_sums;
  p.targeted.resize(static_cast<size_t>(topo.num_vertices));
  for (Index v = 0; v < topo.num_vertices; ++v) {
    p.targeted[static_cast<size_t>(v)] = !std::isnan(target_angle_sums[v]);
  }
  Eigen::VectorXd g;
  gradient(p, scaled_metric(topo, e0, u), g);
  return g;
}

SparseMatrix energy_hessian(const mesh::Topology& topo,
                            const Eigen::VectorXd& e0,
                            const Eigen::VectorXd& u) {
  Problem p;
  p.topo = &topo;
  p.num_var = topo.num_vertices;
  p.var.resize(static_cast<size_t>(topo.num_vertices));
  for (Index v = 0; v < topo.num_vertices; ++v) p.var[static_cast<size_t>(v)] = v;
  build_pattern(p);
  assemble_hessian(p, scaled_metric(topo, e0, u));
  SparseMatrix lower = p.upper.transpose();
  SparseMatrix full = p.upper + lower;
  full.diagonal() -= p.upper.diagonal();
  return full;
}

namespace {

// δ = −L⁻¹ g on the unknowns, 0 elsewhere. The symbolic analysis is done on the first call.
kernels::FactorStatus newton_direction(Problem& p,
                                       kernels::SpdFactorization& chol,
                                       const Eigen::VectorXd& e,
                                       const Eigen::VectorXd& g,
                                       Eigen::VectorXd& delta) {
  assemble_hessian(p, e);
  kernels::FactorStatus fs = kernels::FactorStatus::kOk;
  if (!chol.analyzed()) fs = chol.analyze(p.upper);
  if (fs == kernels::FactorStatus::kOk) fs = chol.factorize(p.upper);
  Eigen::VectorXd rhs(p.num_var), x(p.num_var);
  for (Index v = 0; v < p.topo->num_vertices; ++v) {
    if (p.var[static_cast<size_t>(v)] >= 0) rhs[p.var[static_cast<size_t>(v)]] = -g[v];
  }
  if (fs == kernels::FactorStatus::kOk) fs = chol.solve(rhs, x);
  delta.setZero(p.topo->num_vertices);
  if (fs != kernels::FactorStatus::kOk) return fs;
  for (Index v = 0; v < p.topo->num_vertices; ++v) {
    if (p.var[static_cast<size_t>(v)] >= 0) delta[v] = x[p.var[static_cast<size_t>(v)]];
  }
  return fs;
}

// Stopping rules; each fills summary.status / message when it fires.
bool converged(const Problem& p, const Settings& st, double err, double raw, int it, Summary& s) {
  if (err > st.tol_angle_abs) return false;
  s.status = Status::kConverged;
  s.message = "max angle error " + std::to_string(raw) + " <= tol_angle_abs";
  if (p.gb_residual > st.tol_angle_abs) {
    s.message += " + Gauss-Bonnet residual of the targets " + std::to_string(p.gb_residual);
  }
  s.message += " after " + std::to_string(it) + " iterations";
  return true;
}

// At the rounding floor (Settings::tol_angle_floor): err <= floor and the last step (or the
// line search, `stuck`) did not halve the previous error err_prev.
bool at_floor(const Settings& st, double err, double err_prev, bool stuck, int it, Summary& s) {
  if (!(err <= st.tol_angle_floor) || !(stuck || err > 0.5 * err_prev)) return false;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "max angle error %.3g <= tol_angle_floor %.3g and %s after %d iterations", err,
                st.tol_angle_floor,
                stuck ? "no step lowers it" : "the last Newton step did not halve it", it);
  s.status = Status::kConverged;
  s.message = buf;
  return true;
}

bool out_of_iterations(const Settings& st, double raw, int it, Summary& s) {
  if (it < st.max_iterations) return false;
  s.status = Status::kMaxIterations;
  s.message = "max angle error " + std::to_string(raw) +
              " after max_iterations = " + std::to_string(st.max_iterations);
  return true;
}

bool stop_requested(const Settings& st, double raw, int it, Summary& s) {
  if (!st.should_stop || !st.should_stop()) return false;
  s.status = Status::kStopped;
  s.message = "stopped by should_stop at iteration " + std::to_string(it) + ", max angle error " +
              std::to_string(raw);
  return true;
}

bool factorization_failed(kernels::FactorStatus fs, int it, Summary& s) {
  if (fs == kernels::FactorStatus::kOk) return false;
  s.status = Status::kFactorizationFailed;
  s.message = std::string("Hessian factorization: ") + kernels::to_string(fs) + " at iteration " +
              std::to_string(it);
  return true;
}

bool line_search_failed(const LineSearchResult& ls, double raw, int it, Summary& s) {
  if (ls.accepted) return false;
  s.status = ls.only_invalid ? Status::kTriangleInequality : Status::kLineSearchFailed;
  s.message =
      std::string(ls.only_invalid ? "every step >= min_step broke a triangle inequality"
                                  : "no step >= min_step decreased the energy or the error") +
      " (iteration " + std::to_string(it) + ", max angle error " + std::to_string(raw) + ", " +
      std::to_string(ls.broken_at_full_step) + " faces degenerate at the full Newton step)";
  return true;
}

}  // namespace

Expected<Summary> solve(const mesh::Topology& topo,
                        const Eigen::VectorXd& e0,
                        const Eigen::VectorXd& target_angle_sums,
                        const Settings& settings) {
  if (Result s = check_inputs(topo, e0, target_angle_sums, settings); !s) return s.error();
  Problem p;
  p.topo = &topo;
  p.e0 = e0;
  p.theta = target_angle_sums;
  if (Result s = choose_unknowns(p); !s) return s.error();
  build_pattern(p);
  kernels::SpdFactorization chol;
  Summary sum;
  sum.u = Eigen::VectorXd::Zero(topo.num_vertices);
  sum.gauss_bonnet_residual = p.gb_residual;
  Eigen::VectorXd g, delta;
  double F = energy(topo, e0, sum.u, p.theta);
  LineSearchResult ls;
  double err_prev = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    const Eigen::VectorXd e = scaled_metric(topo, e0, sum.u);
    double raw = 0.0;
    const double err = gradient(p, e, g, &raw);
    sum.history.push_back({it, raw, F, ls.step, ls.backtracks});
    sum.iterations = it;
    sum.max_angle_error = raw;
    if (converged(p, settings, err, raw, it, sum) ||
        at_floor(settings, err, err_prev, false, it, sum) ||
        out_of_iterations(settings, raw, it, sum) || stop_requested(settings, raw, it, sum)) {
      break;
    }
    if (factorization_failed(newton_direction(p, chol, e, g, delta), it, sum)) break;
    const double slope = g.dot(delta);  // ∇Fᵀδ = −gᵀL⁻¹g < 0
    ls = line_search(p, settings, sum.u, delta, F, slope, err, F);
    if (!ls.accepted && at_floor(settings, err, err_prev, true, it, sum)) break;
    if (line_search_failed(ls, raw, it, sum)) break;
    err_prev = err;
  }
  sum.e = scaled_metric(topo, e0, sum.u);
  return sum;
}

}  // namespace bdflat::cetm
