// Small in-memory meshes for the variants / scp tests (no I/O): a bumpy grid disk and a
// triangulated cube surface. Deterministic (seeded) so failures reproduce.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "curvature/curvature.h"
#include "ipm/solver.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"
#include "variants/problem_builder.h"

namespace bdflat::testing {

// (n+1) x (n+1) vertex grid on [0,1]², z = bump·sin(πx)sin(πy) (+ seeded jitter), split
// along alternating diagonals.
inline mesh::Mesh bumpy_disk(int n, double bump, unsigned seed = 7) {
  mesh::Mesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jit(-0.1, 0.1);
  const double pi = std::acos(-1.0);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = double(i) / n, y = double(j) / n;
      const double jx = (i > 0 && i < n) ? jit(rng) / n : 0.0;
      const double jy = (j > 0 && j < n) ? jit(rng) / n : 0.0;
      m.positions.push_back({x + jx, y + jy, bump * std::sin(pi * x) * std::sin(pi * y)});
    }
  }
  auto id = [n](int i, int j) { return static_cast<mesh::Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if ((i + j) % 2 == 0) {
        m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.faces.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  return m;
}

// n x m torus grid (vertex (i, j) = j*n + i, both directions periodic), embedded in 3D as a
// ring torus so that build_topology accepts it; each quad split along its (i,j)-(i+1,j+1)
// diagonal.
inline mesh::Mesh torus_grid(int n, int m) {
  mesh::Mesh t;
  const double pi = std::acos(-1.0);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      const double a = 2 * pi * i / n, b = 2 * pi * j / m;
      t.positions.push_back(
          {(2 + std::cos(b)) * std::cos(a), (2 + std::cos(b)) * std::sin(a), std::sin(b)});
    }
  }
  auto id = [n, m](int i, int j) { return static_cast<mesh::Index>((j % m) * n + (i % n)); };
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < n; ++i) {
      t.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return t;
}

// The flat metric of torus_grid: unit squares, so sides 1 and diagonals 2 (squared).
inline Eigen::VectorXd flat_torus_lengths(const mesh::Topology& topo, int n, int m) {
  Eigen::VectorXd e(topo.num_edges);
  for (mesh::Index k = 0; k < topo.num_edges; ++k) {
    const auto [a, b] = topo.edge_vertices[static_cast<size_t>(k)];
    const int di = std::abs(a % n - b % n), dj = std::abs(a / n - b / n);
    const bool step_i = di == 1 || di == n - 1, step_j = dj == 1 || dj == m - 1;
    e[k] = (step_i ? 1.0 : 0.0) + (step_j ? 1.0 : 0.0);
  }
  return e;
}

inline Eigen::VectorXd squared_lengths(const mesh::Topology& topo, const mesh::Mesh& m) {
  return *curvature::squared_lengths_from_positions(topo, m.positions);
}

// Interior vertices constrained flat (K0 = 0); boundary vertices free.
inline void flat_interior_targets(const mesh::Topology& topo,
                                  Eigen::VectorXd* K0,
                                  std::vector<uint8_t>* constrained) {
  *K0 = Eigen::VectorXd::Zero(topo.num_vertices);
  constrained->assign(static_cast<size_t>(topo.num_vertices), 0);
  for (mesh::Index v = 0; v < topo.num_vertices; ++v) {
    (*constrained)[static_cast<size_t>(v)] =
        topo.vertex_on_boundary[static_cast<size_t>(v)] ? 0 : 1;
  }
}

// bumpy_disk(n, bump) with its topology and squared edge lengths: the shared fixture of the
// builder and SCP tests (each adds its own input() / helpers).
struct BumpyDisk {
  mesh::Mesh mesh;
  mesh::Topology topo;
  Eigen::VectorXd e0;
  explicit BumpyDisk(double bump, int n = 4)
      : mesh(bumpy_disk(n, bump)),
        topo(*mesh::build_topology(mesh)),
        e0(squared_lengths(topo, mesh)) {}
};

// Builder input on (topo, e0): every interior vertex flat, the variant's default bounds
// tightened by `user`, and for V5 the same reference (A0, eta0) on every face.
inline variants::BuilderInput builder_input(const mesh::Topology& topo,
                                            const Eigen::VectorXd& e0,
                                            variants::Variant v,
                                            variants::FaceBounds user,
                                            metric::MetricCoords reference) {
  variants::BuilderInput in;
  in.topology = &topo;
  in.e0 = e0;
  flat_interior_targets(topo, &in.target_curvature, &in.constrained);
  variants::BoundSpec spec;
  spec.global = user;
  in.bounds = *variants::effective_bounds(v, spec, topo.num_faces);
  if (v == variants::Variant::kV5)
    in.reference.assign(static_cast<size_t>(topo.num_faces), reference);
  return in;
}

// Builder input (variant v's bounds) with one constrained vertex c, its target K(e0)_c + dk.
inline variants::BuilderInput one_vertex_input(const mesh::Topology& topo,
                                               const Eigen::VectorXd& e0,
                                               mesh::Index c,
                                               double dk,
                                               variants::Variant v = variants::Variant::kV3) {
  auto in = builder_input(topo, e0, v, {}, {1.0, 0.0, 0.0});
  std::fill(in.constrained.begin(), in.constrained.end(), 0);
  in.constrained[static_cast<size_t>(c)] = 1;
  in.target_curvature[c] = curvature::gaussian_curvature(topo, e0)[c] + dk;
  return in;
}

// a_e = e_e·∂K_v/∂e_e at e0 by central differences in log e (independent of the builder's
// Jacobian).
inline Eigen::VectorXd log_curvature_gradient(const mesh::Topology& topo,
                                              const Eigen::VectorXd& e0,
                                              mesh::Index v) {
  Eigen::VectorXd a(e0.size());
  const double h = 1e-6;
  for (Eigen::Index k = 0; k < e0.size(); ++k) {
    Eigen::VectorXd ep = e0, em = e0;
    ep[k] *= 1 + h;
    em[k] *= 1 - h;
    a[k] =
        (curvature::gaussian_curvature(topo, ep)[v] - curvature::gaussian_curvature(topo, em)[v]) /
        (2 * h);
  }
  return a;
}

// The subproblem of b linearized at e_l, solved with the default IPM settings.
inline Expected<ipm::Result> solve_at(variants::ProblemBuilder& b, const Eigen::VectorXd& e_l) {
  if (auto lin = b.linearize(e_l); !lin) return lin.error();
  ipm::Solver solver(ipm::Settings{});
  return solver.solve(b.problem());
}

}  // namespace bdflat::testing
