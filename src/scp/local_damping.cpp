// Local damping of the SCP step: the overshoot growth and the weight update (local_damping.h),
// and Loop::update_local_damping, which feeds them to the [CLW16] builder.
#include "scp/local_damping.h"

#include <algorithm>
#include <cmath>

#include "curvature/curvature.h"
#include "metric/triangle_metric.h"
#include "scp/loop.h"

namespace bdflat::scp::detail {

Eigen::VectorXd overshoot_growth(const mesh::Topology& topo,
                                 const Eigen::VectorXd& e_star,
                                 const Eigen::VectorXd& target_curvature,
                                 const std::vector<uint8_t>& constrained,
                                 double err_l) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(topo.num_edges);
  auto raise_face = [&](mesh::Index f, double growth) {
    for (const mesh::Index edge : topo.face_edges[static_cast<size_t>(f)]) {
      g[edge] = std::max(g[edge], growth);
    }
  };
  if (!(err_l > 0.0)) return g;
  if (!curvature::check_metric(topo, e_star)) {  // no curvature there: damp the broken faces
    for (mesh::Index f = 0; f < topo.num_faces; ++f) {
      if (!metric::is_valid_triangle(curvature::face_squared_lengths(topo, e_star, f))) {
        raise_face(f, kGrowthCap);  // the faces check_metric rejects
      }
    }
    return g;
  }
  const Eigen::VectorXd k = curvature::gaussian_curvature(topo, e_star);
  std::vector<double> vertex_growth(static_cast<size_t>(topo.num_vertices), 0.0);
  int32_t over = 0, counted = 0;
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    const auto vi = static_cast<size_t>(v);
    if (!constrained[vi] || !topo.vertex_referenced[vi]) continue;
    ++counted;
    const double nu = std::abs(k[v] - target_curvature[v]);
    if (!(nu > err_l)) continue;
    ++over;
    vertex_growth[vi] = std::min(kGrowthCap, std::pow(nu / (0.5 * err_l), 2));
  }
  if (over == 0 || over > kMaxOvershootFraction * counted) return g;
  for (mesh::Index f = 0; f < topo.num_faces; ++f) {
    double growth = 0.0;
    for (const mesh::Index v : topo.faces[static_cast<size_t>(f)]) {
      growth = std::max(growth, vertex_growth[static_cast<size_t>(v)]);
    }
    if (growth > 0.0) raise_face(f, growth);
  }
  return g;
}

void advance_damping(Eigen::VectorXd& c, const Eigen::VectorXd& g) {
  if (c.size() != g.size()) c = Eigen::VectorXd::Ones(g.size());
  for (Eigen::Index e = 0; e < g.size(); ++e) {
    c[e] = g[e] > 1.0 ? std::min(kMaxScale, g[e] * c[e]) : std::max(1.0, kDecay * c[e]);
  }
}

void Loop::update_local_damping(double err_l,
                                const Eigen::VectorXd& e_star,
                                bool accepted,
                                const IterationRecord& rec) {
  if (accepted) short_steps = rec.step <= kShortStep ? short_steps + 1 : 0;
  if (damping.size() == 0 && short_steps < kShortStepsBeforeDamping) return;
  const auto& in = builder.input();
  advance_damping(damping,
                  overshoot_growth(topo, e_star, in.target_curvature, in.constrained, err_l));
  (void)builder.set_edge_proximal_scale(damping);  // in [1, kMaxScale], one per edge
}

}  // namespace bdflat::scp::detail
