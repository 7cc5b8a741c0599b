// Per-face distortion of a UV map read back from an OBJ: the singular values sigma_a >=
// sigma_b of the affine map J from each 3D triangle (in a local orthonormal frame of its
// plane) to its UV triangle [CLW16 §3.1], and from them sqrt(tau) = max(sigma_a, 1/sigma_b)
// [§3.2.1] and k = (sigma_a - sigma_b) / (sigma_a + sigma_b) in [0, 1) [§9.1]. Computed from
// positions and UVs alone, independently of the pipeline's edge-length formulas.
#pragma once

#include <vector>

#include "mesh/mesh.h"

namespace bdflat::cli {

struct FaceDistortion {
  double sigma_a = 0;  // largest singular value of J
  double sigma_b = 0;  // smallest; negative when the UV triangle is flipped (det J < 0)
  double area_3d = 0;  // area of the 3D triangle (histogram weight)
  [[nodiscard]] bool valid() const { return sigma_b > 0; }
  // sqrt(tau) = max(sigma_a, 1/sigma_b); +inf for a flipped or degenerate UV triangle.
  [[nodiscard]] double sqrt_tau() const;
  // k = (sigma_a - sigma_b) / (sigma_a + sigma_b); 1 for a flipped or degenerate triangle.
  [[nodiscard]] double k() const;
};

// Singular values of the 2x2 matrix [[a, b], [c, d]] with the sign of the determinant on
// the smaller one: J = R(phi) diag(s1, s2) R(psi) with s1 = (|z1| + |z2|), s2 = (|z1| - |z2|)
// for z1 = ((a + d) + i(c - b)) / 2, z2 = ((a - d) + i(c + b)) / 2 (the conformal /
// anticonformal split of J).
FaceDistortion singular_values_2x2(double a, double b, double c, double d);

// J of one triangle: 3D corners p0, p1, p2 -> UV corners q0, q1, q2. A 3D triangle of zero
// area gives sigma_a = +inf, sigma_b = 0 (invalid).
FaceDistortion face_distortion(const mesh::Vec3& p0,
                               const mesh::Vec3& p1,
                               const mesh::Vec3& p2,
                               const mesh::Vec2& q0,
                               const mesh::Vec2& q1,
                               const mesh::Vec2& q2);

// Every face of a mesh that carries UVs (mesh.face_uvs per face); positions from `mesh`.
std::vector<FaceDistortion> mesh_distortion(const mesh::Mesh& mesh);

}  // namespace bdflat::cli
