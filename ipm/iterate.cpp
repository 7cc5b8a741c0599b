// Residuals, unscaled metrics, stopping predicates and solution recovery; see iterate.h.
// Unscaling (equilibration.h): x = D x~/tau, s = s~/(E tau), z = E z~/(c tau), y = F y~/(c tau).
#include "ipm/iterate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ipm/sparse_products.h"
#include "ipm/vector_ops.h"

namespace bdflat::ipm::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

double Metrics::merit() const {
  const double m = std::max({pres, dres, gap_rel});
  return std::isfinite(m) ? m : kInf;
}

void compute_residuals(const ScaledProblem& sp,
                       const RowSparseMatrix& g_rows,
                       const Iterate& it,
                       Residuals& r) {
  const Problem& d = sp.data;
  r.Px = sp.Pfull * it.x;
  r.xPx = dot(it.x, r.Px);
  transpose_multiply(d.G, it.z, r.Gtz);
  r.rx = r.Px + r.Gtz + d.q * it.tau;
  if (d.A.rows() > 0) r.rx.noalias() += d.A.transpose() * it.y;
  r.ry = d.A * it.x - d.b * it.tau;
  multiply(g_rows, it.x, r.rz);
  r.rz = r.rz + it.s - d.h * it.tau;  // (G x + s) - h tau
  r.rtau = dot(d.q, it.x) + d.b.dot(it.y) + dot(d.h, it.z) + r.xPx / it.tau + it.kappa;
}

Metrics compute_metrics(const ScaledProblem& sp,
                        const ConeSet& K,
                        const Iterate& it,
                        const Residuals& r) {
  const Problem& d = sp.data;
  const Equilibration& eq = sp.eq;
  const double c = eq.c, tau = it.tau;
  Metrics mt;
  mt.mu = (dot(it.s, it.z) + it.tau * it.kappa) / (K.degree() + 1);
  const double qx = dot(d.q, it.x) / c, xPx = r.xPx / c;  // unnormalized (no tau)
  const double bh = (d.b.dot(it.y) + dot(d.h, it.z)) / c;
  mt.pcost = 0.5 * xPx / (tau * tau) + qx / tau;
  mt.dcost = -0.5 * xPx / (tau * tau) - bh / tau;
  mt.gap = std::abs(mt.pcost - mt.dcost);
  mt.gap_rel = mt.gap / std::max(1.0, std::min(std::abs(mt.pcost), std::abs(mt.dcost)));
  const double nx = inf_norm(eq.D.cwiseProduct(it.x)) / tau;
  const double ns = inf_norm(it.s.cwiseQuotient(eq.E)) / tau;
  const double nz = inf_norm(eq.E.cwiseProduct(it.z)) / (c * tau);
  const double ny = inf_norm(eq.F.cwiseProduct(it.y)) / (c * tau);
  const double pz = inf_norm(r.rz.cwiseQuotient(eq.E)) / tau;
  const double py = inf_norm(r.ry.cwiseQuotient(eq.F)) / tau;
  const double dx = inf_norm(r.rx.cwiseQuotient(eq.D)) / (c * tau);
  mt.pres = std::max(pz, py) / std::max(1.0, sp.norm_h + sp.norm_b + nx + ns);
  mt.dres = dx / std::max(1.0, sp.norm_q + nx + nz + ny);
  // Primal infeasibility: z^ = z/|h'z + b'y| with G'z^ + A'y^ ~ 0.
  mt.pinf_sign = bh < 0.0;
  mt.pinf = kInf;
  if (mt.pinf_sign) {
    Eigen::VectorXd g = r.Gtz;
    if (d.A.rows() > 0) g.noalias() += d.A.transpose() * it.y;
    const double scale = -bh;
    const double res = inf_norm(g.cwiseQuotient(eq.D)) / c / scale;
    const double size =
        (inf_norm(eq.E.cwiseProduct(it.z)) + inf_norm(eq.F.cwiseProduct(it.y))) / c / scale;
    mt.pinf = res / std::max(1.0, size);
  }
  // Dual infeasibility: x^ = x/|q'x| with G x^ + s^ ~ 0, A x^ ~ 0, P x^ ~ 0.
  mt.dinf_sign = qx < 0.0;
  mt.dinf = kInf;
  if (mt.dinf_sign) {
    const Eigen::VectorXd gs = d.G * it.x + it.s;
    const double scale = -qx;
    const Eigen::VectorXd ax = d.A * it.x;
    const double res = std::max({inf_norm(gs.cwiseQuotient(eq.E)), inf_norm(ax.cwiseQuotient(eq.F)),
                                 inf_norm(r.Px.cwiseQuotient(eq.D)) / c}) /
                       scale;
    const double size =
        (inf_norm(eq.D.cwiseProduct(it.x)) + inf_norm(it.s.cwiseQuotient(eq.E))) / scale;
    mt.dinf = res / std::max(1.0, size);
  }
  return mt;
}

bool is_solved(const Metrics& mt, const Settings& s, bool reduced) {
  const double ga = reduced ? s.reduced_tol_gap_abs : s.tol_gap_abs;
  const double gr = reduced ? s.reduced_tol_gap_rel : s.tol_gap_rel;
  const double fe = reduced ? s.reduced_tol_feas : s.tol_feas;
  return mt.pres <= fe && mt.dres <= fe && (mt.gap <= ga || mt.gap_rel <= gr);
}

bool is_primal_infeasible(const Metrics& mt, const Settings& s, bool reduced) {
  const double tol = reduced ? s.reduced_tol_infeas_rel : s.tol_infeas_rel;
  return mt.pinf_sign && mt.pinf <= tol;
}

bool is_dual_infeasible(const Metrics& mt, const Settings& s, bool reduced) {
  const double tol = reduced ? s.reduced_tol_infeas_rel : s.tol_infeas_rel;
  return mt.dinf_sign && mt.dinf <= tol;
}

void write_solution(const ScaledProblem& sp, const Iterate& it, Status status, Result& res) {
  const Equilibration& eq = sp.eq;
  const Problem& d = sp.data;
  const double c = eq.c;
  res.x = eq.D.cwiseProduct(it.x);
  res.s = it.s.cwiseQuotient(eq.E);
  res.z = eq.E.cwiseProduct(it.z) / c;
  res.y = eq.F.cwiseProduct(it.y) / c;
  if (status == Status::kPrimalInfeasible) {
    const double scale = -(d.b.dot(it.y) + d.h.dot(it.z)) / c;  // h'z + b'y -> -1
    res.z /= scale;
    res.y /= scale;
    res.x.setZero();
    res.s.setZero();
  } else if (status == Status::kDualInfeasible) {
    const double scale = -d.q.dot(it.x) / c;  // q'x -> -1
    res.x /= scale;
    res.s /= scale;
    res.z.setZero();
    res.y.setZero();
  } else {
    res.x /= it.tau;
    res.s /= it.tau;
    res.z /= it.tau;
    res.y /= it.tau;
  }
  for (Eigen::VectorXd* v : {&res.x, &res.s, &res.z, &res.y}) {
    if (!v->allFinite()) v->setZero();  // never return NaN
  }
}

}  // namespace bdflat::ipm::detail
