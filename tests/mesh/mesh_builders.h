// Small hand-built meshes for the mesh/io/cli tests: tetrahedron, planar grid disk,
// open cylinder, torus, Moebius band. All counter-clockwise seen from outside
// (the Moebius band cannot be, by construction).
#pragma once

#include <cmath>

#include "mesh/mesh.h"

namespace bdflat::mesh::testing {

inline Mesh tetrahedron() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

// (nx+1) x (ny+1) vertices in the unit square (z = 0), 2 nx ny ccw triangles.
inline Mesh grid_disk(Index nx, Index ny) {
  Mesh m;
  for (Index j = 0; j <= ny; ++j) {
    for (Index i = 0; i <= nx; ++i) m.positions.push_back({double(i) / nx, double(j) / ny, 0.0});
  }
  auto id = [nx](Index i, Index j) { return j * (nx + 1) + i; };
  for (Index j = 0; j < ny; ++j) {
    for (Index i = 0; i < nx; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Grid of n (around) x rows quads on a surface given by pos(i, j); i wraps (mod n),
// j wraps iff wrap_j.
template <class Pos>
Mesh wrapped_grid(Index n, Index rows, bool wrap_j, Pos pos) {
  Mesh m;
  const Index nj = wrap_j ? rows : rows + 1;
  for (Index j = 0; j < nj; ++j) {
    for (Index i = 0; i < n; ++i) m.positions.push_back(pos(i, j));
  }
  auto id = [n, nj](Index i, Index j) { return (j % nj) * n + (i % n); };
  for (Index j = 0; j < rows; ++j) {
    for (Index i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

inline Mesh cylinder(Index n, Index rows) {
  return wrapped_grid(n, rows, false, [n](Index i, Index j) {
    const double t = 2.0 * M_PI * i / n;
    return Vec3{std::cos(t), std::sin(t), double(j)};
  });
}

inline Mesh torus(Index n, Index m) {
  return wrapped_grid(n, m, true, [n, m](Index i, Index j) {
    const double u = 2.0 * M_PI * i / n;
    const double v = 2.0 * M_PI * j / m;
    const double r = 2.0 + std::cos(v);
    return Vec3{r * std::cos(u), r * std::sin(u), std::sin(v)};
  });
}

// Moebius band with n quads: vertices (top_i, bot_i); the last quad joins with a twist.
inline Mesh moebius(Index n) {
  Mesh m;
  for (Index i = 0; i < n; ++i) {
    const double u = 2.0 * M_PI * i / n;
    for (double s : {-0.3, 0.3}) {
      const double r = 1.0 + s * std::cos(u / 2);
      m.positions.push_back({r * std::cos(u), r * std::sin(u), s * std::sin(u / 2)});
    }
  }
  for (Index i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    Index c = 2 * (i + 1), d = 2 * (i + 1) + 1;
    if (i == n - 1) {
      c = 1;  // twist: top joins bottom
      d = 0;
    }
    m.faces.push_back({a, b, d});
    m.faces.push_back({a, d, c});
  }
  return m;
}

// Two triangle fans glued at vertex 0 (a bowtie): non-manifold vertex.
inline Mesh bowtie() {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  m.faces = {{0, 1, 2}, {0, 3, 4}};
  return m;
}

}  // namespace bdflat::mesh::testing
