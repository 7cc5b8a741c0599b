// place_cones (cone_placement.h): the greedy loop. Steps: curvature K0 and the cotangent
// Laplacian at e0; the Poisson solve with the given targets; while the stopping rule does
// not hold, one more cone at the eligible vertex of largest |u| (capacitance update, a
// refactorization every kRefactorEvery cones); final angles (cone_angles.h); a re-solve with
// the final angles as the independent measure of the result (final_log_range).
#include "cone_placement/cone_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cetm/cetm.h"
#include "cone_placement/cone_angles.h"
#include "cone_placement/scale_factor_solver.h"
#include "curvature/curvature.h"
#include "io/cones.h"
#include "kernels/blas_info.h"
#include "kernels/timer.h"
#include "mesh/topology.h"
#include "metric/angles.h"

namespace bdflat::cone_placement {
namespace {

// Capacitance columns kept before refactoring: k solves + a k x k system per cone vs. one
// factorization; 32 keeps G at 32 |V| doubles.
constexpr int32_t kRefactorEvery = 32;
constexpr uint8_t kNeighbour = 1, kHard = 2;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

struct State {
  const mesh::Topology* topo = nullptr;
  Eigen::VectorXd k0;              // curvature at e0
  Eigen::VectorXd b;               // K_hat − K0 at prescribed vertices
  std::vector<uint8_t> dirichlet;  // free vertices and placed cones
  // Eligibility: kHard for boundary, free vertices and cones, kNeighbour next to a cone
  // (taken only when no other vertex is left and the cones are still invalid).
  std::vector<uint8_t> blocked;
  std::vector<Index> placed;
};

Eigen::VectorXd vertex_areas(const mesh::Topology& topo, const Eigen::VectorXd& e0) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(topo.num_vertices);
  for (Index f = 0; f < topo.num_faces; ++f) {
    const double third = metric::triangle_area(curvature::face_squared_lengths(topo, e0, f)) / 3;
    for (Index v : topo.faces[static_cast<size_t>(f)]) a[v] += third;
  }
  return a;
}

void block_around(State& st, Index v) {
  st.blocked[static_cast<size_t>(v)] = kHard;
  for (Index w : mesh::vertex_neighbors(*st.topo, v)) {
    uint8_t& b = st.blocked[static_cast<size_t>(w)];
    b = std::max(b, kNeighbour);
  }
}

State initial_state(const mesh::Topology& topo,
                    const Eigen::VectorXd& e0,
                    const std::vector<double>& theta) {
  State st;
  st.topo = &topo;
  st.k0 = curvature::gaussian_curvature(topo, e0);
  const Eigen::VectorXd flat = curvature::flat_angle_sums(topo);
  const auto n = static_cast<size_t>(topo.num_vertices);
  st.b = Eigen::VectorXd::Zero(topo.num_vertices);
  st.dirichlet.assign(n, 0);
  st.blocked.assign(n, 0);
  for (size_t v = 0; v < n; ++v) {
    const auto i = static_cast<Eigen::Index>(v);
    if (topo.vertex_referenced[v] == 0 || std::isnan(theta[v])) {
      st.dirichlet[v] = 1;
      st.blocked[v] = kHard;
      continue;
    }
    st.b[i] = (flat[i] - theta[v]) - st.k0[i];
    if (topo.vertex_on_boundary[v] != 0) st.blocked[v] = kHard;
  }
  for (size_t v = 0; v < n; ++v) {
    if (st.dirichlet[v] == 0 && topo.vertex_on_boundary[v] == 0 &&
        std::fabs(theta[v] - kTwoPi) > 1e-9) {
      block_around(st, static_cast<Index>(v));  // a given cone
    }
  }
  return st;
}

// Max over components of max u − min u (referenced vertices).
double log_range(const State& st, const ScaleFactorSolver& solver) {
  const std::vector<Index>& comp = solver.vertex_component();
  const auto nc = static_cast<size_t>(st.topo->num_components);
  std::vector<double> lo(nc, INFINITY), hi(nc, -INFINITY);
  for (size_t v = 0; v < comp.size(); ++v) {
    if (comp[v] == mesh::kInvalid) continue;
    const double u = solver.u()[static_cast<Eigen::Index>(v)];
    lo[static_cast<size_t>(comp[v])] = std::min(lo[static_cast<size_t>(comp[v])], u);
    hi[static_cast<size_t>(comp[v])] = std::max(hi[static_cast<size_t>(comp[v])], u);
  }
  double r = 0;
  for (size_t c = 0; c < nc; ++c) r = std::max(r, hi[c] - lo[c]);
  return r;
}

// The induced angle of every placed cone; returns the one farthest outside the valid
// range (2π if all are valid), so "valid" is kMinConeAngle <= worst <= kMaxConeAngle.
double placed_angles(const State& st, const ScaleFactorSolver& solver, std::vector<double>* theta) {
  const Eigen::VectorXd dk = solver.curvature_change();
  double worst = kTwoPi, worst_excess = 0;
  for (Index c : st.placed) {
    const double t = kTwoPi - (st.k0[c] + dk[c]);
    (*theta)[static_cast<size_t>(c)] = t;
    const double excess = std::max(kMinConeAngle - t, t - kMaxConeAngle);
    if (excess > worst_excess) {
      worst_excess = excess;
      worst = t;
    }
  }
  return worst;
}

// The eligible vertex of largest |u| (blocked below `level`); in a component whose targets
// violate Gauss-Bonnet (no Dirichlet vertex yet, Σ b != 0), that component first: it cannot
// be flat without.
Index next_cone(const State& st, const ScaleFactorSolver& solver, uint8_t level) {
  const std::vector<Index>& comp = solver.vertex_component();
  const std::vector<double>& psum = solver.projected_sum();
  auto needs_cone = [&](size_t v) {
    return std::fabs(psum[static_cast<size_t>(comp[v])]) > 1e-9 * (1.0 + double(comp.size()));
  };
  bool any_needed = false;
  for (size_t v = 0; v < comp.size() && !any_needed; ++v) {
    any_needed = st.blocked[v] < level && needs_cone(v);
  }
  Index best = mesh::kInvalid;
  double best_abs = -1;
  for (size_t v = 0; v < comp.size(); ++v) {
    if (st.blocked[v] >= level || (any_needed && !needs_cone(v))) continue;
    const double a = std::fabs(solver.u()[static_cast<Eigen::Index>(v)]);
    if (a > best_abs) {
      best_abs = a;
      best = static_cast<Index>(v);
    }
  }
  return best;
}

bool gauss_bonnet_satisfiable(const ScaleFactorSolver& solver) {
  for (double s : solver.projected_sum()) {
    if (std::fabs(s) > 1e-9 * (1.0 + double(solver.vertex_component().size()))) return false;
  }
  return true;
}

Status add_cone(State& st, ScaleFactorSolver& solver, Index v) {
  st.placed.push_back(v);
  st.dirichlet[static_cast<size_t>(v)] = 1;
  block_around(st, v);
  if (solver.component_pinned(v) || solver.num_added() >= kRefactorEvery) {
    return solver.reset(st.dirichlet, st.b);
  }
  return solver.add_dirichlet(v);
}

// The greedy loop; fills result->stop / message / history and theta at the placed cones.
Status greedy(State& st, ScaleFactorSolver& solver, const Settings& s, Result* r) {
  r->target_log_range = 2 * std::log(s.cone_sigma);
  if (auto rs = solver.reset(st.dirichlet, st.b); !rs) return rs;
  for (;;) {
    const double range = log_range(st, solver);
    const double worst = placed_angles(st, solver, &r->theta_hat);
    const bool valid = worst >= kMinConeAngle && worst <= kMaxConeAngle;
    r->history.push_back({static_cast<int32_t>(st.placed.size()), range, worst});
    r->log_range = range;
    const std::string now = std::to_string(st.placed.size()) + " cones, u range " +
                            fmt("%.4g", range) + " (target " + fmt("%.4g", r->target_log_range) +
                            ")";
    if (range <= r->target_log_range && valid && gauss_bonnet_satisfiable(solver)) {
      r->stop = StopReason::kTargetReached;
      r->message = now;
      return ok();
    }
    if (static_cast<int32_t>(st.placed.size()) >= s.max_cones) {
      r->stop = StopReason::kMaxCones;
      r->message = now + ": max_cones reached";
      break;
    }
    Index v = next_cone(st, solver, kNeighbour);
    if (v == mesh::kInvalid && !(valid && gauss_bonnet_satisfiable(solver))) {
      v = next_cone(st, solver, kHard);  // tiny meshes: adjacent cones rather than none
    }
    if (v == mesh::kInvalid) {
      r->stop = StopReason::kNoCandidates;
      r->message = now + ": no eligible vertex left";
      break;
    }
    if (auto a = add_cone(st, solver, v); !a) return a;
  }
  if (!gauss_bonnet_satisfiable(solver)) {
    return make_error(
        ErrorCode::kInvalidCones,
        "cone placement: a closed component needs cones for Gauss-Bonnet, but " + r->message);
  }
  return ok();
}

}  // namespace

const char* to_string(StopReason r) noexcept {
  switch (r) {
    case StopReason::kTargetReached:
      return "target_reached";
    case StopReason::kMaxCones:
      return "max_cones";
    case StopReason::kNoCandidates:
      return "no_candidates";
  }
  return "?";
}

Status Settings::validate() const {
  if (!(cone_sigma > 1) || !std::isfinite(cone_sigma)) {
    return make_error(ErrorCode::kInvalidArgument, "cone_sigma must be finite and > 1");
  }
  if (max_cones < 0) return make_error(ErrorCode::kInvalidArgument, "max_cones must be >= 0");
  if (quantum != 0) {
    const double k = kTwoPi / quantum;
    if (!(quantum > 0) || !std::isfinite(k) || std::fabs(k - std::round(k)) > 1e-9) {
      return make_error(ErrorCode::kInvalidArgument,
                        "quantum must be 0 or 2pi/k for an integer k >= 1 (e.g. pi/2)");
    }
  }
  return ok();
}

Expected<Result> place_cones(const mesh::Topology& topo,
                             const Eigen::VectorXd& e0,
                             const std::vector<double>& given_theta,
                             const Settings& settings) {
  kernels::Timer timer;
  // One OpenBLAS thread: CHOLMOD's supernodal BLAS calls here are small, and OpenBLAS's own
  // threads spent most of the time in sched_yield (igea 270K: 16.2 s, 68% spinning).
  const kernels::ScopedBlasThreads one_blas_thread(1);
  if (auto v = settings.validate(); !v) return v.error();
  if (e0.size() != topo.num_edges || given_theta.size() != static_cast<size_t>(topo.num_vertices)) {
    return make_error(ErrorCode::kInvalidArgument,
                      "cone placement: metric / targets do not match the mesh");
  }
  if (auto c = curvature::check_metric(topo, e0); !c) return c.error();
  State st = initial_state(topo, e0, given_theta);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(topo.num_vertices);
  auto solver =
      ScaleFactorSolver::create(topo, cetm::energy_hessian(topo, e0, zero), vertex_areas(topo, e0));
  if (!solver) return solver.error();
  Result r;
  r.theta_hat = given_theta;
  if (auto g = greedy(st, *solver, settings, &r); !g) return g.error();
  if (auto f = finalize_cone_angles(topo, st.placed, settings.quantum,
                                    {kMinConeAngle, kMaxConeAngle}, &r.theta_hat, &r.num_clamped);
      !f) {
    return f.error();
  }
  if (r.num_clamped > 0) {
    r.message += "; " + std::to_string(r.num_clamped) + " cone angles clamped into [pi/4, 4pi]";
  }
  // Independent measure: the Poisson solve with every final angle prescribed.
  State fin = initial_state(topo, e0, r.theta_hat);
  if (auto rs = solver->reset(fin.dirichlet, fin.b); !rs) return rs.error();
  r.final_log_range = log_range(fin, *solver);
  for (double res : io::gauss_bonnet_residuals(topo, r.theta_hat)) {
    if (!std::isnan(res))
      r.gauss_bonnet_residual = std::max(r.gauss_bonnet_residual, std::fabs(res));
  }
  for (Index c : st.placed) {
    const double t = r.theta_hat[static_cast<size_t>(c)];
    if (std::fabs(t - kTwoPi) > 1e-12) r.cones.push_back({c, t});
  }
  r.num_factorizations = solver->num_factorizations();
  r.seconds = timer.seconds();
  return r;
}

}  // namespace bdflat::cone_placement
