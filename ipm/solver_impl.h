// Internal to ipm/: Solver::Impl, the state and named steps of the IPM (solver.cpp)
// driven by Solver::solve (solver_loop.cpp).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>

#include "ipm/iterate.h"
#include "ipm/kkt_system.h"
#include "ipm/solver.h"

namespace bdflat::ipm {

using detail::Iterate;
using detail::Metrics;
using detail::Residuals;
using detail::ScaledProblem;

// Bookkeeping of the main loop: outcome so far, best iterate, step statistics.
struct LoopState {
  Status status = Status::kMaxIterations;
  std::string message;
  Iterate best;
  Metrics best_m;
  double best_merit = std::numeric_limits<double>::infinity();
  // pres, dres, absolute gap and mu at the last progress (see the stall rule).
  std::array<double, 4> progress_ref = {
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  int32_t k = 0, small_steps = 0, since_best = 0, refine = 0, retries = 0;
  int32_t total_retries = 0;  // retries summed over the solve (Result::factor_retries)
  double alpha = 0.0, sigma = 0.0;
};

struct Solver::Impl {
  Settings settings;
  std::optional<Problem> pattern;  // problem whose pattern the KKT analysis belongs to
  ConeSet K;
  KktSystem kkt;
  int32_t total_analyses = 0;

  std::optional<Iterate> warm;  // set_warm_start(): (x, s, y, z) in problem units
  double warm_weight = 0.0;
  void blend_warm_start();  // it := the blend of set_warm_start() (solver.cpp)

  // Per-solve state.
  ScaledProblem sp;
  Iterate it;
  Residuals r;
  NtScaling W;
  Eigen::VectorXd x1, y1, z1;  // K v1 = [-q; b; h]
  double den = 0.0;            // dtau denominator
  Timings* timings = nullptr;

  ::bdflat::Status prepare(const Problem& p);
  bool factor_kkt(const NtScaling& scaling, int32_t& retries);
  bool initialize();
  void shift_into_cones();  // s, z into int K by Settings::start_point (solver.cpp)
  bool scale_cones();
  struct Dir {
    Eigen::VectorXd x, y, z, s;
    double tau = 0, kappa = 0;
    int32_t refine = 0;
  };
  // Stores v1 (solution of K v1 = [-q; b; h]) and the dtau denominator `den`.
  void finish_constant(KktVectors& v1);
  // Right-hand side of a direction (t = lambda \ d_s kept for the s step) and its
  // completion from the K solve v2 (dtau, dx = v2 + dtau v1, ds, dkappa).
  void direction_rhs(double one_minus_sigma,
                     const Eigen::VectorXd& ds_rhs,
                     Eigen::VectorXd& t,
                     KktVectors& rhs);
  void direction_finish(double one_minus_sigma,
                        const Eigen::VectorXd& t,
                        double dkappa_rhs,
                        const KktVectors& v2,
                        Dir& d);
  // v1 and the affine direction (d_s = lambda o lambda) from one batched solve.
  void constant_and_affine(const Eigen::VectorXd& ll, Dir& aff);
  // max_refine: refinement steps for this direction (< 0: settings.refine_max_iter).
  void direction(double one_minus_sigma,
                 const Eigen::VectorXd& ds_rhs,
                 double dkappa_rhs,
                 int32_t max_refine,
                 Dir& d);
  // Gondzio centrality correctors on the combined direction dir (step st.alpha); see
  // centrality_corrector.cpp. Updates dir and st.alpha.
  void correct_centrality(const Metrics& mt, LoopState& st, Dir& dir);
  double step_length(const Dir& d, double fraction) const;
  void take_step(const Dir& d, double alpha);
  // One Mehrotra predictor-corrector iteration from the current iterate (whose metrics
  // are mt); false (with st.status/message set) on numerical failure.
  bool predictor_corrector(const Metrics& mt, LoopState& st);
  // The stopping predicates, in order; true (with st.status/message set) to stop.
  bool check_termination(const Metrics& mt, double elapsed, LoopState& st) const;
  // Restores the best iterate if not converged, applies the reduced tolerances, fills res.
  void finalize(const Problem& problem, LoopState& st, Result& res);
};

}  // namespace bdflat::ipm
