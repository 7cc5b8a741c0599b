// Procedural test meshes for curvature/ and cetm/ tests: closed surfaces of genus 0-3
// and surfaces with boundary, all counter-clockwise (outward) oriented.
#pragma once

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>
#include <vector>

#include "mesh/mesh.h"

namespace bdflat::testmesh {

inline mesh::Mesh tetrahedron() {
  mesh::Mesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.faces = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  return m;
}

inline mesh::Mesh octahedron() {
  mesh::Mesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

// (n+1) x (n+1) vertex grid on [0,1]², 2n² triangles, a disk (χ = 1). Slightly jittered
// deterministically so that angles are not all 45/90 degrees.
inline mesh::Mesh grid_disk(int n) {
  mesh::Mesh m;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = static_cast<double>(i) / n, y = static_cast<double>(j) / n;
      const double jit = (i > 0 && i < n && j > 0 && j < n) ? 0.15 / n : 0.0;
      m.positions.push_back({x + jit * std::sin(7.0 * i + 3.0 * j), y + jit * std::cos(5.0 * i + j),
                             0.2 * std::sin(3 * x) * std::cos(2 * y)});
    }
  }
  auto id = [n](int i, int j) { return static_cast<mesh::Index>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Torus of revolution, n x m quads split in two (genus 1, χ = 0).
inline mesh::Mesh torus(int n, int m_, double R = 2.0, double r = 0.7) {
  mesh::Mesh m;
  for (int j = 0; j < m_; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m_;
      m.positions.push_back({(R + r * std::cos(v)) * std::cos(u),
                             (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  }
  auto id = [&](int i, int j) { return static_cast<mesh::Index>((j % m_) * n + (i % n)); };
  for (int j = 0; j < m_; ++j) {
    for (int i = 0; i < n; ++i) {
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

// Boundary surface of a one-voxel-thick slab of (2g+1) x 3 unit cells with g isolated
// holes at cells (2h+1, 1): a closed surface of genus g (χ = 2 − 2g).
inline mesh::Mesh voxel_genus(int g) {
  const int nx = 2 * g + 1, ny = 3;
  auto filled = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z != 0 || x >= nx || y >= ny) return false;
    return !(y == 1 && x % 2 == 1);
  };
  mesh::Mesh m;
  std::map<std::tuple<int, int, int>, mesh::Index> ids;
  auto vid = [&](int x, int y, int z) {
    auto [it, inserted] =
        ids.emplace(std::make_tuple(x, y, z), static_cast<mesh::Index>(ids.size()));
    if (inserted) {
      // Jitter positions (deterministic) so the surface is not made of right isosceles only.
      const double t = 0.13 * std::sin(1.7 * x + 2.3 * y + 3.1 * z);
      m.positions.push_back({x + t, y - t, z + 0.5 * t});
    }
    return it->second;
  };
  const int dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int x = 0; x < nx; ++x) {
    for (int y = 0; y < ny; ++y) {
      if (!filled(x, y, 0)) continue;
      for (const auto& d : dirs) {
        if (filled(x + d[0], y + d[1], d[2])) continue;
        // Face of the unit cube [x,x+1]x[y,y+1]x[0,1] with outward normal d: pick two
        // tangent axes (a, b) with a × b = d.
        int axis = d[0] ? 0 : (d[1] ? 1 : 2);
        const int sgn = d[0] + d[1] + d[2];
        int a = (axis + 1) % 3, b = (axis + 2) % 3;
        if (sgn < 0) std::swap(a, b);
        std::array<int, 3> base{x, y, 0};
        if (sgn > 0) base[axis] += 1;
        std::array<mesh::Index, 4> q;
        const int corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        for (int c = 0; c < 4; ++c) {
          std::array<int, 3> p = base;
          p[a] += corners[c][0];
          p[b] += corners[c][1];
          q[c] = vid(p[0], p[1], p[2]);
        }
        m.faces.push_back({q[0], q[1], q[2]});
        m.faces.push_back({q[0], q[2], q[3]});
      }
    }
  }
  return m;
}

// Cylinder (annulus, χ = 0, two boundary loops): n around, h rows.
inline mesh::Mesh cylinder(int n, int h) {
  mesh::Mesh m;
  for (int j = 0; j <= h; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = 2 * std::numbers::pi * (i + 0.5 * j) / n;
      m.positions.push_back({std::cos(u), std::sin(u), 0.4 * j});
    }
  }
  auto id = [&](int i, int j) { return static_cast<mesh::Index>(j * n + (i % n)); };
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < n; ++i) {
      // Row j+1 is rotated by half a step: (i, j+1) sits between (i, j) and (i+1, j).
      m.faces.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
      m.faces.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return m;
}

}  // namespace bdflat::testmesh
