// The bumpy disk of the SCP tests (tests/variants/test_meshes.h, bump 0.35) with its builder
// input for a variant: uniform bounds as given, the V2-V5 weights of §5 at their defaults.
#pragma once

#include <algorithm>

#include "metric/triangle_metric.h"
#include "variants/test_meshes.h"

namespace bdflat::testing {

struct ScpDisk : BumpyDisk {
  ScpDisk() : BumpyDisk(0.35) {}
  variants::BuilderInput input(variants::Variant v, variants::FaceBounds user = {}) const {
    return builder_input(topo, e0, v, user, {1.0, 0.0, 0.0});
  }
};

// V4 from metric::distortion directly: max_i |η_i| = (σa² − σb²)/4, and the largest
// relative violation of σb² ≥ 1 (1e300 for an invalid triangle).
struct V4Check {
  double energy = 0.0;
  double violation = -1.0;
};
inline V4Check v4_check(const ScpDisk& d, const Eigen::VectorXd& e) {
  V4Check c;
  for (mesh::Index f = 0; f < d.topo.num_faces; ++f) {
    const auto dist = metric::distortion(curvature::face_squared_lengths(d.topo, d.e0, f),
                                         curvature::face_squared_lengths(d.topo, e, f));
    if (!dist.valid) return {0.0, 1e300};
    c.energy = std::max(c.energy, 0.25 * (dist.sigma_a_sq - dist.sigma_b_sq));
    c.violation = std::max(c.violation, 1.0 - dist.sigma_b_sq);
  }
  return c;
}

}  // namespace bdflat::testing
