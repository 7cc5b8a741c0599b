// finalize_cone_angles (cone_angles.h): per-component Gauss-Bonnet correction of the placed
// cone angles, exact or quantized (largest-remainder rounding).
#include "cone_placement/cone_angles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/cones.h"
#include "mesh/topology.h"

namespace bdflat::cone_placement {
namespace {

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// Moves the cones of one component by ±q until their angle sum has grown by m·q. The cones
// whose exact angle was closest to the other side of its rounding move first.
Status distribute(std::vector<mesh::Index> cones,
                  const std::vector<double>& exact,
                  long m,
                  double q,
                  size_t component,
                  std::vector<double>* theta) {
  const double hi = std::floor(2 * kTwoPi / q + 1e-9) * q;
  const double dir = m > 0 ? 1.0 : -1.0;
  // Remainder toward dir: (exact − rounded)·dir, largest first.
  std::sort(cones.begin(), cones.end(), [&](mesh::Index a, mesh::Index b) {
    const double ra = (exact[static_cast<size_t>(a)] - (*theta)[static_cast<size_t>(a)]) * dir;
    const double rb = (exact[static_cast<size_t>(b)] - (*theta)[static_cast<size_t>(b)]) * dir;
    return ra != rb ? ra > rb : a < b;
  });
  long left = std::labs(m);
  for (int pass = 0; left > 0 && pass < 8; ++pass) {
    for (mesh::Index c : cones) {
      if (left == 0) break;
      double& t = (*theta)[static_cast<size_t>(c)];
      const double next = t + dir * q;
      if (next < q - 1e-12 || next > hi + 1e-12) continue;
      t = next;
      --left;
    }
  }
  if (left != 0) {
    return make_error(ErrorCode::kInvalidCones,
                      "cone placement: the cones of component " + std::to_string(component) +
                          " cannot take the Gauss-Bonnet correction as multiples of " + fmt(q) +
                          " within [" + fmt(q) + ", 4pi]");
  }
  return ok();
}

// Clamps the component's cones into [lo, hi]; on a closed component the angle the clamp
// removed (or added) goes to the unclamped cones in proportion to their room to the bound,
// so the angle sum (Gauss-Bonnet) is unchanged and no cone leaves [lo, hi].
Status clamp_component(const std::vector<mesh::Index>& cones,
                       bool closed,
                       AngleBounds b,
                       size_t component,
                       std::vector<double>* theta,
                       int32_t* num_clamped) {
  double delta = 0;
  std::vector<mesh::Index> rest;
  for (mesh::Index c : cones) {
    double& t = (*theta)[static_cast<size_t>(c)];
    const double clamped = std::clamp(t, b.min, b.max);
    if (clamped == t) {
      rest.push_back(c);
      continue;
    }
    delta += clamped - t;
    t = clamped;
    ++*num_clamped;
  }
  if (!closed || delta == 0) return ok();
  auto room = [&](mesh::Index c) {
    const double t = (*theta)[static_cast<size_t>(c)];
    return delta < 0 ? b.max - t : t - b.min;
  };
  double total = 0;
  for (mesh::Index c : rest) total += room(c);
  if (total < std::fabs(delta)) {
    return make_error(ErrorCode::kInvalidCones,
                      "cone placement: the " + std::to_string(cones.size()) +
                          " cones of component " + std::to_string(component) +
                          " cannot all get angles in [" + fmt(b.min) + ", " + fmt(b.max) +
                          "] (Gauss-Bonnet); allow more cones");
  }
  const double share = -delta / total;
  for (mesh::Index c : rest) (*theta)[static_cast<size_t>(c)] += share * room(c);
  return ok();
}

}  // namespace

double round_angle(double x, double q) {
  const double hi = std::floor(2 * kTwoPi / q + 1e-9);
  return std::clamp(std::round(x / q), 1.0, hi) * q;
}

Status finalize_cone_angles(const mesh::Topology& topo,
                            const std::vector<mesh::Index>& placed,
                            double quantum,
                            AngleBounds bounds,
                            std::vector<double>* theta,
                            int32_t* num_clamped) {
  const std::vector<mesh::Index> comp = mesh::vertex_components(topo);
  const auto nc = static_cast<size_t>(topo.num_components);
  std::vector<std::vector<mesh::Index>> by_comp(nc);
  for (mesh::Index c : placed)
    by_comp[static_cast<size_t>(comp[static_cast<size_t>(c)])].push_back(c);
  *num_clamped = 0;
  const std::vector<double> before = io::gauss_bonnet_residuals(topo, *theta);
  for (size_t k = 0; k < nc; ++k) {
    if (auto s = clamp_component(by_comp[k], !std::isnan(before[k]), bounds, k, theta, num_clamped);
        !s) {
      return s;
    }
  }
  const std::vector<double> exact = *theta;
  if (quantum > 0) {
    for (mesh::Index c : placed) {
      (*theta)[static_cast<size_t>(c)] = round_angle(exact[static_cast<size_t>(c)], quantum);
    }
  }
  // Residual Σ K_hat − 2πχ: K_hat drops by δ when θ grows by δ, so θ must grow by r in total.
  const std::vector<double> res = io::gauss_bonnet_residuals(topo, *theta);
  for (size_t k = 0; k < nc; ++k) {
    if (std::isnan(res[k]) || by_comp[k].empty()) continue;
    if (quantum <= 0) {
      for (mesh::Index c : by_comp[k]) {
        (*theta)[static_cast<size_t>(c)] += res[k] / static_cast<double>(by_comp[k].size());
      }
      continue;
    }
    const double steps = res[k] / quantum;
    const long m = std::lround(steps);
    if (std::fabs(steps - static_cast<double>(m)) > 1e-6) {
      return make_error(ErrorCode::kInvalidCones,
                        "cone placement: on component " + std::to_string(k) +
                            " the given cones leave a Gauss-Bonnet residual " + fmt(res[k]) +
                            " that is not a multiple of the quantum " + fmt(quantum));
    }
    if (m != 0) {
      if (auto s = distribute(by_comp[k], exact, m, quantum, k, theta); !s) return s;
    }
  }
  return ok();
}

}  // namespace bdflat::cone_placement
