// Procedural meshes with known flat metrics for the layout tests: a jittered planar grid,
// a flat torus (periodic grid, lengths from the unwrapped coordinates), an open flat
// cylinder, surfaces of voxel sets (a subdivided cube = 1 voxel, rings of genus 1 and 2:
// intrinsically flat except at lattice corners), and helpers (3-D squared lengths, cones
// from the angle sums of metric::corner_angles, cut-mesh topology).
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "layout/cut_mesh.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"
#include "metric/angles.h"

namespace bdflat::layout::testing {

using mesh::Index;
using mesh::Mesh;
using mesh::Topology;
using mesh::Vec2;
using mesh::Vec3;

// A mesh with, per face corner, coordinates in a flat chart (for periodic meshes the
// unwrapped coordinates, so that the flat metric is ℓ² = |p_i − p_j|² within each face).
struct FlatMesh {
  Mesh mesh;
  std::vector<std::array<Vec2, 3>> corner_xy;
};

// (nx+1) x (ny+1) grid in [0, nx] x [0, ny] (z = 0), interior vertices jittered in-plane by
// up to `jitter` (seeded), ccw triangles.
inline FlatMesh planar_grid(Index nx, Index ny, double jitter, unsigned seed = 7) {
  FlatMesh fm;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-jitter, jitter);
  for (Index j = 0; j <= ny; ++j) {
    for (Index i = 0; i <= nx; ++i) {
      const bool inner = i > 0 && j > 0 && i < nx && j < ny;
      const double x = i + (inner ? d(rng) : 0.0), y = j + (inner ? d(rng) : 0.0);
      fm.mesh.positions.push_back({x, y, 0.0});
    }
  }
  auto id = [nx](Index i, Index j) { return j * (nx + 1) + i; };
  for (Index j = 0; j < ny; ++j) {
    for (Index i = 0; i < nx; ++i) {
      fm.mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      fm.mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  for (const auto& f : fm.mesh.faces) {
    std::array<Vec2, 3> c{};
    for (size_t k = 0; k < 3; ++k) {
      const auto& p = fm.mesh.positions[static_cast<size_t>(f[k])];
      c[k] = {p[0], p[1]};
    }
    fm.corner_xy.push_back(c);
  }
  return fm;
}

// n x m quads, i wraps; j wraps iff closed (torus) else open cylinder. 3-D positions on an
// embedded torus / cylinder (only for validation); the flat metric is that of the
// unwrapped grid with cell size (w, h).
inline FlatMesh periodic_grid(Index n, Index m, bool closed, double w = 1.0, double h = 1.3) {
  FlatMesh fm;
  const Index nj = closed ? m : m + 1;
  for (Index j = 0; j < nj; ++j) {
    for (Index i = 0; i < n; ++i) {
      const double u = 2.0 * std::numbers::pi * i / n, v = 2.0 * std::numbers::pi * j / m;
      const double r = closed ? 2.0 + std::cos(v) : 1.0;
      fm.mesh.positions.push_back(
          {r * std::cos(u), r * std::sin(u), closed ? std::sin(v) : double(j)});
    }
  }
  auto id = [n, nj](Index i, Index j) { return (j % nj) * n + (i % n); };
  for (Index j = 0; j < m; ++j) {
    for (Index i = 0; i < n; ++i) {
      const Vec2 p00{i * w, j * h}, p10{(i + 1) * w, j * h}, p11{(i + 1) * w, (j + 1) * h},
          p01{i * w, (j + 1) * h};
      fm.mesh.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      fm.corner_xy.push_back({p00, p10, p11});
      fm.mesh.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      fm.corner_xy.push_back({p00, p11, p01});
    }
  }
  return fm;
}

// ℓ² per edge from per-corner flat coordinates; also returns the largest disagreement
// between the two faces of an edge (0 for a consistent flat metric).
inline std::vector<double> flat_lengths(const Topology& topo,
                                        const FlatMesh& fm,
                                        double* max_disagreement = nullptr) {
  std::vector<double> l(static_cast<size_t>(topo.num_edges), -1.0);
  double worst = 0.0;
  for (size_t f = 0; f < fm.corner_xy.size(); ++f) {
    for (size_t k = 0; k < 3; ++k) {
      const Vec2& a = fm.corner_xy[f][(k + 1) % 3];
      const Vec2& b = fm.corner_xy[f][(k + 2) % 3];
      const double d = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]);
      double& le = l[static_cast<size_t>(topo.face_edges[f][k])];
      if (le >= 0.0) worst = std::max(worst, std::abs(le - d));
      le = d;
    }
  }
  if (max_disagreement != nullptr) *max_disagreement = worst;
  return l;
}

inline std::vector<double> lengths_3d(const Topology& topo, const Mesh& m) {
  std::vector<double> l;
  for (const auto& ev : topo.edge_vertices) {
    const Vec3& p = m.positions[static_cast<size_t>(ev[0])];
    const Vec3& q = m.positions[static_cast<size_t>(ev[1])];
    l.push_back((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                (p[2] - q[2]) * (p[2] - q[2]));
  }
  return l;
}

// Surface of a union of unit voxels (cells (x, y, z) listed), each voxel face split into
// s x s quads, 2 triangles each, ccw seen from outside.
inline Mesh voxel_surface(const std::vector<std::array<int, 3>>& voxels, int s) {
  Mesh m;
  std::map<std::array<int, 3>, Index> ids;
  auto vid = [&](const std::array<int, 3>& p) {
    auto [it, inserted] = ids.emplace(p, static_cast<Index>(m.positions.size()));
    if (inserted) m.positions.push_back({p[0] / double(s), p[1] / double(s), p[2] / double(s)});
    return it->second;
  };
  auto has = [&](std::array<int, 3> c) {
    for (const auto& v : voxels) {
      if (v == c) return true;
    }
    return false;
  };
  // Per axis a and sign: tangent axes (u, v) with e_u x e_v = ±e_a.
  const int tu[2][3] = {{2, 0, 1}, {1, 2, 0}};  // [sign<0 ? 0 : 1][axis]
  const int tv[2][3] = {{1, 2, 0}, {2, 0, 1}};
  for (const auto& c : voxels) {
    for (int a = 0; a < 3; ++a) {
      for (int sg = 0; sg < 2; ++sg) {
        std::array<int, 3> nb = c;
        nb[static_cast<size_t>(a)] += sg == 1 ? 1 : -1;
        if (has(nb)) continue;
        const auto u = static_cast<size_t>(tu[sg][a]), v = static_cast<size_t>(tv[sg][a]);
        std::array<int, 3> base{c[0] * s, c[1] * s, c[2] * s};
        base[static_cast<size_t>(a)] += sg * s;
        for (int i = 0; i < s; ++i) {
          for (int j = 0; j < s; ++j) {
            auto p = [&](int di, int dj) {
              std::array<int, 3> q = base;
              q[u] += i + di;
              q[v] += j + dj;
              return vid(q);
            };
            m.faces.push_back({p(0, 0), p(1, 0), p(1, 1)});
            m.faces.push_back({p(0, 0), p(1, 1), p(0, 1)});
          }
        }
      }
    }
  }
  return m;
}

// Cones: interior vertices whose angle sum (metric::corner_angles of ell_sq) differs from 2π.
inline std::vector<uint8_t> cones_from_lengths(const Topology& topo,
                                               const std::vector<double>& l,
                                               std::vector<double>* angle_sum = nullptr) {
  std::vector<double> sum(static_cast<size_t>(topo.num_vertices), 0.0);
  for (size_t f = 0; f < topo.face_edges.size(); ++f) {
    const auto& fe = topo.face_edges[f];
    const auto a =
        metric::corner_angles({l[static_cast<size_t>(fe[0])], l[static_cast<size_t>(fe[1])],
                               l[static_cast<size_t>(fe[2])]});
    for (size_t k = 0; k < 3; ++k) sum[static_cast<size_t>(topo.faces[f][k])] += a[k];
  }
  std::vector<uint8_t> cone(sum.size(), 0);
  for (size_t v = 0; v < sum.size(); ++v) {
    cone[v] = topo.vertex_on_boundary[v] == 0 && std::abs(sum[v] - 2.0 * std::numbers::pi) > 1e-9;
  }
  if (angle_sum != nullptr) *angle_sum = sum;
  return cone;
}

// The cut mesh as a Mesh (positions copied from the original vertices), for build_topology.
inline Mesh cut_as_mesh(const Mesh& m, const CutMesh& cm) {
  Mesh out;
  for (Index v : cm.cut_vertex_vertex) out.positions.push_back(m.positions[static_cast<size_t>(v)]);
  out.faces = cm.face_cut_vertices;
  return out;
}

}  // namespace bdflat::layout::testing
