// Angle sums, Gaussian curvature [CLW16 Eq. 4] and the curvature Jacobian [CLW16 App. C]
// on a mesh::Topology. The Jacobian pattern is built once (one entry per (vertex, edge)
// of each incident face, duplicates merged) with a per-face scatter map into the CSC
// value array; update() only overwrites values, in a fixed serial order.
#include "curvature/curvature.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "kernels/parallel_for.h"
#include "metric/angles.h"

namespace bdflat::curvature {

using metric::Sq3;

Expected<Eigen::VectorXd> squared_lengths_from_positions(const mesh::Topology& topo,
                                                         const std::vector<mesh::Vec3>& positions) {
  if (static_cast<Index>(positions.size()) != topo.num_vertices) {
    return make_error(ErrorCode::kInvalidArgument,
                      "squared_lengths_from_positions: " + std::to_string(positions.size()) +
                          " positions for " + std::to_string(topo.num_vertices) + " vertices");
  }
  Eigen::VectorXd e(topo.num_edges);
  for (Index i = 0; i < topo.num_edges; ++i) {
    const auto& ev = topo.edge_vertices[static_cast<size_t>(i)];
    const mesh::Vec3& p = positions[static_cast<size_t>(ev[0])];
    const mesh::Vec3& q = positions[static_cast<size_t>(ev[1])];
    const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
    e[i] = dx * dx + dy * dy + dz * dz;
  }
  return e;
}

Expected<Eigen::VectorXd> input_metric(const mesh::Topology& topo,
                                       const std::vector<mesh::Vec3>& positions) {
  auto e = squared_lengths_from_positions(topo, positions);
  if (!e) return e.error();
  if (auto st = check_metric(topo, *e); !st) {
    return make_error(ErrorCode::kInvalidMesh,
                      "nearly degenerate triangle: " + st.error().message +
                          " in double precision, so no metric can start from it; remove or "
                          "repair this sliver");
  }
  return e;
}

SmallestCorner smallest_corner(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  SmallestCorner s;
  for (Index f = 0; f < topo.num_faces; ++f) {
    for (const double a : metric::corner_angles(face_squared_lengths(topo, e, f))) {
      if (a < s.angle) {
        s.angle = a;
        s.face = f;
      }
    }
  }
  return s;
}

std::array<double, 3> face_squared_lengths(const mesh::Topology& topo,
                                           const Eigen::VectorXd& e,
                                           Index f) {
  const mesh::Tri& fe = topo.face_edges[static_cast<size_t>(f)];
  return {e[fe[0]], e[fe[1]], e[fe[2]]};
}

Status check_metric(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  if (e.size() != topo.num_edges) {
    return make_error(ErrorCode::kInvalidArgument, "metric has " + std::to_string(e.size()) +
                                                       " entries for " +
                                                       std::to_string(topo.num_edges) + " edges");
  }
  for (Index i = 0; i < topo.num_edges; ++i) {
    if (!std::isfinite(e[i]) || !(e[i] > 0.0)) {
      return make_error(
          ErrorCode::kInvalidArgument,
          "edge " + std::to_string(i) + ": squared length " + std::to_string(e[i]) + " is not > 0");
    }
  }
  for (Index f = 0; f < topo.num_faces; ++f) {
    const Sq3 l = face_squared_lengths(topo, e, f);
    const metric::TriangleCheck c = metric::check_triangle(l);
    if (c != metric::TriangleCheck::kValid) {
      const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "face %d (vertices %d %d %d): %s (squared lengths %.17g, "
                    "%.17g, %.17g)",
                    static_cast<int>(f), static_cast<int>(t[0]), static_cast<int>(t[1]),
                    static_cast<int>(t[2]), metric::to_string(c), l[0], l[1], l[2]);
      return make_error(ErrorCode::kInvalidArgument, buf);
    }
  }
  return ok();
}

Eigen::VectorXd angle_sums(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(topo.num_vertices);
  for (Index f = 0; f < topo.num_faces; ++f) {
    const std::array<double, 3> a = metric::corner_angles(face_squared_lengths(topo, e, f));
    const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) s[t[k]] += a[k];
  }
  return s;
}

Eigen::VectorXd flat_angle_sums(const mesh::Topology& topo) {
  Eigen::VectorXd flat(topo.num_vertices);
  for (Index v = 0; v < topo.num_vertices; ++v) {
    const size_t i = static_cast<size_t>(v);
    if (!topo.vertex_referenced[i]) {
      flat[v] = 0.0;
    } else {
      flat[v] = topo.vertex_on_boundary[i] ? std::numbers::pi : 2.0 * std::numbers::pi;
    }
  }
  return flat;
}

Eigen::VectorXd gaussian_curvature(const mesh::Topology& topo, const Eigen::VectorXd& e) {
  return flat_angle_sums(topo) - angle_sums(topo, e);
}

double max_curvature_error(const mesh::Topology& topo,
                           const Eigen::VectorXd& e,
                           const Eigen::VectorXd& target_curvature,
                           const std::vector<uint8_t>& constrained) {
  const Eigen::VectorXd K = gaussian_curvature(topo, e);
  double err = 0.0;
  for (Index v = 0; v < topo.num_vertices; ++v) {
    const auto i = static_cast<size_t>(v);
    if (constrained[i] && topo.vertex_referenced[i]) {
      err = std::max(err, std::abs(K[v] - target_curvature[v]));
    }
  }
  return err;
}

CurvatureJacobian::CurvatureJacobian(const mesh::Topology& topo)
    : topo_(&topo), flat_(flat_angle_sums(topo)), curvature_(flat_) {
  using Triplet = Eigen::Triplet<double, int32_t>;
  std::vector<Triplet> trip;
  trip.reserve(9 * static_cast<size_t>(topo.num_faces));
  for (Index f = 0; f < topo.num_faces; ++f) {
    const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
    const mesh::Tri& fe = topo.face_edges[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      for (int m = 0; m < 3; ++m) trip.emplace_back(t[k], fe[m], 0.0);
    }
  }
  jacobian_.resize(topo.num_vertices, topo.num_edges);
  jacobian_.setFromTriplets(trip.begin(), trip.end());
  jacobian_.makeCompressed();
  // Scatter map: the value slot of (row faces[f][k], column face_edges[f][m]).
  scatter_.resize(9 * static_cast<size_t>(topo.num_faces));
  const int32_t* outer = jacobian_.outerIndexPtr();
  const int32_t* inner = jacobian_.innerIndexPtr();
  for (Index f = 0; f < topo.num_faces; ++f) {
    const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
    const mesh::Tri& fe = topo.face_edges[static_cast<size_t>(f)];
    for (int k = 0; k < 3; ++k) {
      for (int m = 0; m < 3; ++m) {
        const int32_t* begin = inner + outer[fe[m]];
        const int32_t* end = inner + outer[fe[m] + 1];
        const int32_t* it = std::lower_bound(begin, end, t[k]);
        scatter_[9 * static_cast<size_t>(f) + static_cast<size_t>(3 * k + m)] =
            static_cast<int32_t>(it - inner);
      }
    }
  }
}

void CurvatureJacobian::update(const Eigen::VectorXd& e) {
  const mesh::Topology& topo = *topo_;
  // Per-face kernels in parallel into the face-owned workspace (12 doubles per face:
  // 3 angles, 9 derivatives), then a serial scatter in face order, so the values are
  // bit-identical at any thread count.
  workspace_.resize(12 * static_cast<size_t>(topo.num_faces));
  kernels::parallel_for(topo.num_faces, [&](int64_t fi) {
    const Index f = static_cast<Index>(fi);
    const metric::AngleData a = metric::angle_data(face_squared_lengths(topo, e, f));
    double* w = workspace_.data() + 12 * static_cast<size_t>(f);
    for (int k = 0; k < 3; ++k) {
      w[k] = a.angle[k];
      for (int m = 0; m < 3; ++m) w[3 + 3 * k + m] = a.d_angle[k][m];
    }
  });
  double* values = jacobian_.valuePtr();
  std::fill(values, values + jacobian_.nonZeros(), 0.0);
  curvature_ = flat_;
  for (Index f = 0; f < topo.num_faces; ++f) {
    const mesh::Tri& t = topo.faces[static_cast<size_t>(f)];
    const int32_t* slot = scatter_.data() + 9 * static_cast<size_t>(f);
    const double* w = workspace_.data() + 12 * static_cast<size_t>(f);
    for (int k = 0; k < 3; ++k) {
      curvature_[t[k]] -= w[k];
      // K_v = flat − Σ α  ⇒  ∂K_v/∂l = −Σ_f ∂α_{f,v}/∂l.
      for (int m = 0; m < 3; ++m) values[slot[3 * k + m]] -= w[3 + 3 * k + m];
    }
  }
}

}  // namespace bdflat::curvature
