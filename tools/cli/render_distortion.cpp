// Per-face singular values of the 3D -> UV affine map (see render_distortion.h).
#include "render_distortion.h"

#include <cmath>
#include <limits>

namespace bdflat::cli {

double FaceDistortion::sqrt_tau() const {
  if (!valid()) return std::numeric_limits<double>::infinity();
  return std::max(sigma_a, 1.0 / sigma_b);
}

double FaceDistortion::k() const {
  if (!valid()) return 1.0;
  return (sigma_a - sigma_b) / (sigma_a + sigma_b);
}

FaceDistortion singular_values_2x2(double a, double b, double c, double d) {
  // J z = z1 z + z2 conj(z): |z1| +- |z2| are the singular values, and sign(det J) =
  // sign(|z1|^2 - |z2|^2), so |z1| - |z2| carries the orientation.
  const double z1 = 0.5 * std::hypot(a + d, c - b);
  const double z2 = 0.5 * std::hypot(a - d, c + b);
  FaceDistortion out;
  out.sigma_a = z1 + z2;
  out.sigma_b = z1 - z2;
  return out;
}

FaceDistortion face_distortion(const mesh::Vec3& p0,
                               const mesh::Vec3& p1,
                               const mesh::Vec3& p2,
                               const mesh::Vec2& q0,
                               const mesh::Vec2& q1,
                               const mesh::Vec2& q2) {
  const mesh::Vec3 e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const mesh::Vec3 e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
  const mesh::Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                     e1[0] * e2[1] - e1[1] * e2[0]};
  const double len1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  const double twice_area = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  FaceDistortion out;
  out.area_3d = 0.5 * twice_area;
  if (!(len1 > 0) || !(twice_area > 0)) {
    out.sigma_a = std::numeric_limits<double>::infinity();
    out.sigma_b = 0;
    return out;
  }
  // Local frame: x along e1, y in the plane, so P = [[x1, x2], [0, y2]] holds the corners
  // p1 - p0, p2 - p0 as columns, with y2 = 2 area / |e1| > 0.
  const double x1 = len1;
  const double x2 = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / len1;
  const double y2 = twice_area / len1;
  // Q = [[u1, u2], [v1, v2]] (UV corners relative to q0); J = Q P^-1 with
  // P^-1 = [[1/x1, -x2/(x1 y2)], [0, 1/y2]].
  const double u1 = q1[0] - q0[0], v1 = q1[1] - q0[1];
  const double u2 = q2[0] - q0[0], v2 = q2[1] - q0[1];
  const double a = u1 / x1, c = v1 / x1;
  const double b = (u2 - u1 * x2 / x1) / y2;
  const double d = (v2 - v1 * x2 / x1) / y2;
  out = singular_values_2x2(a, b, c, d);
  out.area_3d = 0.5 * twice_area;
  return out;
}

std::vector<FaceDistortion> mesh_distortion(const mesh::Mesh& mesh) {
  std::vector<FaceDistortion> out(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const mesh::Tri& t = mesh.faces[f];
    const mesh::Tri& u = mesh.face_uvs[f];
    auto p = [&](int k) -> const mesh::Vec3& {
      return mesh.positions[static_cast<size_t>(t[static_cast<size_t>(k)])];
    };
    auto q = [&](int k) -> const mesh::Vec2& {
      return mesh.uvs[static_cast<size_t>(u[static_cast<size_t>(k)])];
    };
    out[f] = face_distortion(p(0), p(1), p(2), q(0), q(1), q(2));
  }
  return out;
}

}  // namespace bdflat::cli
