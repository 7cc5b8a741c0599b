// Distortion statistics of a final metric [CLW16 §3.1, §9.1: √τ, σa, 1/σb, k] and the
// reference metric coordinates of a UV map for V5 [§6.2.3, Eq. 10].
#include <algorithm>
#include <cmath>
#include <string>

#include "curvature/curvature.h"
#include "metric/triangle_metric.h"
#include "pipeline/pipeline.h"

namespace bdflat::pipeline {

DistortionStats distortion_stats(const mesh::Topology& topo,
                                 const Eigen::VectorXd& e0,
                                 const Eigen::VectorXd& e) {
  DistortionStats s;
  double total = 0;
  auto add = [](Stat& st, double v, double w) {
    st.max = std::max(st.max, v);
    st.mean += w * v;
  };
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const auto l0 = curvature::face_squared_lengths(topo, e0, f);
    const metric::Distortion d =
        metric::distortion(l0, curvature::face_squared_lengths(topo, e, f));
    const double w = std::sqrt(std::max(metric::t_squared(l0), 0.0));
    total += w;
    const double inf = std::numeric_limits<double>::infinity();
    add(s.sqrt_tau, d.valid ? std::sqrt(d.tau) : inf, w);
    add(s.sigma_a, d.sigma_a, w);
    add(s.inv_sigma_b, d.valid && d.sigma_b > 0 ? 1.0 / d.sigma_b : inf, w);
    add(s.k, d.k, w);
  }
  if (total > 0) {
    for (Stat* st : {&s.sqrt_tau, &s.sigma_a, &s.inv_sigma_b, &s.k}) st->mean /= total;
  }
  return s;
}

Expected<std::vector<metric::MetricCoords>> reference_coords(
    const mesh::Topology& topo,
    const Eigen::VectorXd& e0,
    const std::vector<mesh::Vec2>& uvs,
    const std::vector<mesh::Tri>& face_uvs) {
  if (face_uvs.size() != static_cast<size_t>(topo.num_faces)) {
    return make_error(ErrorCode::kInvalidArgument, "reference map: one UV triple per face needed");
  }
  std::vector<metric::Sq3> luv(static_cast<size_t>(topo.num_faces));
  double area3 = 0, area_uv = 0;
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    const mesh::Tri& t = face_uvs[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      const auto idx = t[static_cast<size_t>(k)];
      if (idx < 0 || static_cast<size_t>(idx) >= uvs.size()) {
        return make_error(ErrorCode::kInvalidArgument, "reference map: face " + std::to_string(f) +
                                                           " has UV index " + std::to_string(idx) +
                                                           " out of range");
      }
    }
    for (int k = 0; k < 3; ++k) {  // l[k]: the side opposite corner k
      const mesh::Vec2& p = uvs[static_cast<size_t>(t[static_cast<size_t>((k + 1) % 3)])];
      const mesh::Vec2& q = uvs[static_cast<size_t>(t[static_cast<size_t>((k + 2) % 3)])];
      luv[static_cast<size_t>(f)][static_cast<size_t>(k)] =
          (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]);
    }
    if (metric::t_squared(luv[static_cast<size_t>(f)]) <= 0.0) {
      return make_error(ErrorCode::kInvalidArgument, "reference map: UV triangle of face " +
                                                         std::to_string(f) + " is degenerate");
    }
    area_uv += std::sqrt(metric::t_squared(luv[static_cast<size_t>(f)]));
    area3 += std::sqrt(metric::t_squared(curvature::face_squared_lengths(topo, e0, f)));
  }
  const double scale_sq = area3 / area_uv;  // squared lengths scale like areas
  std::vector<metric::MetricCoords> out(static_cast<size_t>(topo.num_faces));
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    metric::Sq3 l1 = luv[static_cast<size_t>(f)];
    for (double& x : l1) x *= scale_sq;
    out[static_cast<size_t>(f)] =
        metric::metric_coords(curvature::face_squared_lengths(topo, e0, f), l1);
  }
  return out;
}

}  // namespace bdflat::pipeline
