// Synthetic SOCP of the V1 shape [CLW16 §8.1, docs/design.md §3] for benchmarks
// and tests (docs/design.md §3): a jittered grid mesh with a random diagonal per
// quad; unknowns (e, t, u), e = squared edge lengths; per triangle two Q³ cones
//   (t - A_i(e), η1_i(e), η2_i(e)) ∈ Q³   (σ1² = A + |η| <= t, t shared: dense column)
//   (A_i(e) - 1, η1_i(e), η2_i(e)) ∈ Q³   (σ2² = A - |η| >= 1)
// and 2 rows per interior vertex  -u <= J_v e - r_v <= u  (J = d curvature / d e at the
// original metric, random target r); minimize t + λ u. Header-only, deterministic seed.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <unordered_map>
#include <vector>

#include "ipm/problem.h"

namespace bdflat::bench {

struct SyntheticSettings {
  int32_t triangles =
      10000;            // target triangle count; the grid is k x k quads, k = round(sqrt(N/2))
  uint32_t seed = 1;    // std::mt19937 seed for jitter, diagonals and targets
  double jitter = 0.2;  // vertex jitter, fraction of the grid spacing (uniform in ±jitter/2)
  double target_scale = 0.05;  // r_v uniform in [-target_scale, target_scale] (radians)
  double lambda = 10.0;        // weight of u in the objective t + λ u
};

struct SyntheticMesh {
  std::vector<Eigen::Vector2d> vertices;
  std::vector<std::array<int32_t, 3>> triangles;  // CCW
  std::vector<std::array<int32_t, 2>> edges;      // (min, max) vertex ids
  std::vector<std::array<int32_t, 3>> tri_edges;  // edge opposite corner k of each triangle
  std::vector<int32_t> interior_row;              // per vertex: curvature row or -1 (boundary)
  int32_t num_interior = 0;
};

// Linear maps l -> A, η1, η2 of one triangle (coefficients on its squared lengths l_k,
// l_k = edge opposite corner k). The metric M (2x2 SPD) of the new lengths in the
// original planar frame solves d_kᵀ M d_k = l_k for the original edge vectors d_k;
// A = tr(M)/2, η = ((M11 - M22)/2, M12), so the eigenvalues of M (the squared singular
// values of the map) are σ² = A ± |η|, and A = 1, η = 0 at l = original lengths.
struct TriangleMaps {
  std::array<double, 3> A, eta1, eta2;
};

inline TriangleMaps triangle_maps(const std::array<Eigen::Vector2d, 3>& p) {
  Eigen::Matrix3d D;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d d = p[(k + 2) % 3] - p[(k + 1) % 3];
    D.row(k) << d.x() * d.x(), 2 * d.x() * d.y(), d.y() * d.y();  // · (M11, M12, M22)
  }
  const Eigen::Matrix3d Dinv = D.inverse();
  TriangleMaps t{};
  for (int j = 0; j < 3; ++j) {
    t.A[j] = 0.5 * (Dinv(0, j) + Dinv(2, j));
    t.eta1[j] = 0.5 * (Dinv(0, j) - Dinv(2, j));
    t.eta2[j] = Dinv(1, j);
  }
  return t;
}

// g[k][j] = ∂α_k/∂l_j: corner angle α_k opposite l_k, with a = l_k, b, c the other two:
// cos α = (b + c - a) / (2√(bc))  (law of cosines in squared lengths), hence
// ∂α/∂a = 1/(2√(bc) sin α),  ∂α/∂b = -(a + b - c)/(4 b √(bc) sin α)  (b <-> c likewise).
inline std::array<std::array<double, 3>, 3> angle_gradients(const std::array<double, 3>& l) {
  std::array<std::array<double, 3>, 3> g{};
  for (int k = 0; k < 3; ++k) {
    const int kb = (k + 1) % 3, kc = (k + 2) % 3;
    const double a = l[k], b = l[kb], c = l[kc];
    const double rbc = std::sqrt(b * c);
    const double cos_a = (b + c - a) / (2 * rbc);
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    g[k][k] = 1 / (2 * rbc * sin_a);
    g[k][kb] = -(a + b - c) / (4 * b * rbc * sin_a);
    g[k][kc] = -(a + c - b) / (4 * c * rbc * sin_a);
  }
  return g;
}

inline int32_t synthetic_grid_size(int32_t triangles) {
  return std::max<int32_t>(1, static_cast<int32_t>(std::lround(std::sqrt(triangles / 2.0))));
}

inline SyntheticMesh make_grid_mesh(int32_t k, uint32_t seed, double jitter) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  SyntheticMesh m;
  const auto id = [k](int32_t i, int32_t j) { return j * (k + 1) + i; };
  for (int32_t j = 0; j <= k; ++j) {
    for (int32_t i = 0; i <= k; ++i) {
      const double jx = jitter * u(rng), jy = jitter * u(rng);
      m.vertices.emplace_back(i + jx, j + jy);
      const bool interior = i > 0 && j > 0 && i < k && j < k;
      m.interior_row.push_back(interior ? m.num_interior++ : -1);
    }
  }
  for (int32_t j = 0; j < k; ++j) {
    for (int32_t i = 0; i < k; ++i) {
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng() & 1u) {
        m.triangles.push_back({a, b, c}), m.triangles.push_back({a, c, d});
      } else {
        m.triangles.push_back({a, b, d}), m.triangles.push_back({b, c, d});
      }
    }
  }
  std::unordered_map<int64_t, int32_t> edge_id;
  for (const auto& t : m.triangles) {
    std::array<int32_t, 3> te{};
    for (int c = 0; c < 3; ++c) {
      const int32_t v0 = std::min(t[(c + 1) % 3], t[(c + 2) % 3]);
      const int32_t v1 = std::max(t[(c + 1) % 3], t[(c + 2) % 3]);
      const int64_t key = static_cast<int64_t>(v0) * (k + 1) * (k + 1) + v1;
      auto [it, inserted] = edge_id.emplace(key, static_cast<int32_t>(m.edges.size()));
      if (inserted) m.edges.push_back({v0, v1});
      te[c] = it->second;
    }
    m.tri_edges.push_back(te);
  }
  return m;
}

inline std::array<double, 3> original_lengths(const SyntheticMesh& m, int32_t f) {
  std::array<double, 3> l{};
  for (int c = 0; c < 3; ++c) {
    const auto& t = m.triangles[f];
    l[c] = (m.vertices[t[(c + 2) % 3]] - m.vertices[t[(c + 1) % 3]]).squaredNorm();
  }
  return l;
}

// Curvature Jacobian J (num_interior x |E|): J_v = -Σ_corners at v ∂α/∂e [CLW16 Eq. 4].
inline ipm::SparseMatrix curvature_jacobian(const SyntheticMesh& m) {
  std::vector<Eigen::Triplet<double, int32_t>> t;
  for (int32_t f = 0; f < static_cast<int32_t>(m.triangles.size()); ++f) {
    const auto g = angle_gradients(original_lengths(m, f));
    for (int c = 0; c < 3; ++c) {
      const int32_t row = m.interior_row[m.triangles[f][c]];
      if (row < 0) continue;
      for (int j = 0; j < 3; ++j) t.emplace_back(row, m.tri_edges[f][j], -g[c][j]);
    }
  }
  ipm::SparseMatrix J(m.num_interior, static_cast<int32_t>(m.edges.size()));
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

// The problem; variables: e (|E|), then t, then u. Rows of G: 2 per interior vertex
// (J_v e - u <= r_v, -J_v e - u <= -r_v), then two Q³ per triangle.
inline ipm::Problem make_synthetic_socp(const SyntheticSettings& s,
                                        SyntheticMesh* mesh_out = nullptr) {
  const SyntheticMesh m = make_grid_mesh(synthetic_grid_size(s.triangles), s.seed, s.jitter);
  const auto ne = static_cast<int32_t>(m.edges.size()),
             nf = static_cast<int32_t>(m.triangles.size());
  const int32_t t_col = ne, u_col = ne + 1, nl = 2 * m.num_interior;
  std::mt19937 rng(s.seed + 7919u);
  std::uniform_real_distribution<double> ur(-s.target_scale, s.target_scale);
  ipm::Problem p;
  p.q = ipm::Vector::Zero(ne + 2);
  p.q[t_col] = 1.0, p.q[u_col] = s.lambda;
  p.h = ipm::Vector::Zero(nl + 6 * nf);
  std::vector<Eigen::Triplet<double, int32_t>> g;
  g.reserve(static_cast<size_t>(26 * nf));
  const ipm::SparseMatrix J = curvature_jacobian(m);
  const ipm::SparseMatrix Jt = J.transpose();  // column v = row v of J
  for (int32_t v = 0; v < m.num_interior; ++v) {
    const double r = ur(rng);
    for (ipm::SparseMatrix::InnerIterator it(Jt, v); it; ++it) {
      g.emplace_back(2 * v, static_cast<int32_t>(it.row()), it.value());
      g.emplace_back(2 * v + 1, static_cast<int32_t>(it.row()), -it.value());
    }
    g.emplace_back(2 * v, u_col, -1.0), g.emplace_back(2 * v + 1, u_col, -1.0);
    p.h[2 * v] = r, p.h[2 * v + 1] = -r;
  }
  for (int32_t f = 0; f < nf; ++f) {
    const auto& tr = m.triangles[f];
    const TriangleMaps tm =
        triangle_maps({m.vertices[tr[0]], m.vertices[tr[1]], m.vertices[tr[2]]});
    const int32_t r0 = nl + 6 * f;  // s = h - G x:  s0 = t - A(e);  s3 = A(e) - 1
    for (int j = 0; j < 3; ++j) {
      const int32_t col = m.tri_edges[f][j];
      g.emplace_back(r0, col, tm.A[j]);
      g.emplace_back(r0 + 1, col, -tm.eta1[j]), g.emplace_back(r0 + 2, col, -tm.eta2[j]);
      g.emplace_back(r0 + 3, col, -tm.A[j]);
      g.emplace_back(r0 + 4, col, -tm.eta1[j]), g.emplace_back(r0 + 5, col, -tm.eta2[j]);
    }
    g.emplace_back(r0, t_col, -1.0);
    p.h[r0 + 3] = -1.0;
  }
  p.G.resize(nl + 6 * nf, ne + 2);
  p.G.setFromTriplets(g.begin(), g.end());
  p.G.makeCompressed();
  p.P.resize(ne + 2, ne + 2);
  p.A.resize(0, ne + 2);
  p.b.resize(0);
  p.cones.nonneg = nl;
  p.cones.soc.assign(static_cast<size_t>(2 * nf), 3);
  if (mesh_out != nullptr) *mesh_out = m;
  return p;
}

}  // namespace bdflat::bench
