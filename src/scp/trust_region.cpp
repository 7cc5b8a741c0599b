// Radius update of the SCP trust region (see trust_region.h) [NW06 §4.1, Alg. 4.1].
#include "scp/trust_region.h"

#include <algorithm>
#include <cmath>

namespace bdflat::scp {

double trust_ratio(const TrustStep& t) {
  if (!(t.predicted_decrease > 0.0)) return t.actual_decrease > 0.0 ? 1.0 : 0.0;
  return t.actual_decrease / t.predicted_decrease;
}

double next_trust_radius(double delta, const TrustStep& t, const TrustRule& rule) {
  const double rho = trust_ratio(t);
  double next = delta;
  if (rho < rule.shrink_ratio || t.step < 1.0) {
    next = rule.shrink_factor * delta;  // poor model, or the line search cut the step
  } else if (rho > rule.grow_ratio && t.log_ratio >= 0.5 * delta) {
    next = 2.0 * delta;  // good model on (nearly) the whole box
  }
  return std::clamp(next, rule.min_radius, rule.max_radius);
}

double max_log_ratio(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double d = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(std::log(a[i] / b[i])));
  return d;
}

}  // namespace bdflat::scp
