// Signed UV areas: the 2-D cross product, one face at a time.
#include "layout/uv_checks.h"

#include <array>
#include <cmath>
#include <string>

namespace bdflat::layout {

Expected<UvAreaStats> uv_face_areas(const std::vector<mesh::Tri>& face_uvs,
                                    const std::vector<mesh::Vec2>& uvs) {
  UvAreaStats s;
  s.signed_area.reserve(face_uvs.size());
  for (size_t f = 0; f < face_uvs.size(); ++f) {
    std::array<mesh::Vec2, 3> p{};
    for (size_t k = 0; k < 3; ++k) {
      const mesh::Index i = face_uvs[f][k];
      if (i < 0 || static_cast<size_t>(i) >= uvs.size()) {
        return make_error(ErrorCode::kInvalidArgument,
                          "uv_face_areas: face " + std::to_string(f) + " corner " +
                              std::to_string(k) + " has UV index " + std::to_string(i) +
                              " outside [0, " + std::to_string(uvs.size()) + ")");
      }
      p[k] = uvs[static_cast<size_t>(i)];
      if (!std::isfinite(p[k][0]) || !std::isfinite(p[k][1])) {
        return make_error(ErrorCode::kInvalidArgument, "uv_face_areas: UV " + std::to_string(i) +
                                                           " (face " + std::to_string(f) +
                                                           ") is not finite");
      }
    }
    const double ux = p[1][0] - p[0][0], uy = p[1][1] - p[0][1];
    const double vx = p[2][0] - p[0][0], vy = p[2][1] - p[0][1];
    const double area = 0.5 * (ux * vy - uy * vx);
    s.signed_area.push_back(area);
    if (area < 0.0) ++s.num_flipped;
    if (area == 0.0) ++s.num_zero;
    s.total_area += area;
    if (s.min_area_face == mesh::kInvalid || area < s.min_area) {
      s.min_area = area;
      s.min_area_face = static_cast<mesh::Index>(f);
    }
  }
  return s;
}

}  // namespace bdflat::layout
