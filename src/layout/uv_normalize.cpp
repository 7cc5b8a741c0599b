#include "layout/uv_normalize.h"

#include <algorithm>
#include <limits>

namespace bdflat::layout {

double normalize_uvs(std::vector<mesh::Vec2>* uvs) {
  if (uvs->empty()) return 1.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  mesh::Vec2 lo{kInf, kInf}, hi{-kInf, -kInf};
  for (const mesh::Vec2& p : *uvs) {
    for (size_t k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  }
  const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double scale = extent > 0 ? 1.0 / extent : 1.0;
  for (mesh::Vec2& p : *uvs) {
    for (size_t k = 0; k < 2; ++k) p[k] = (p[k] - lo[k]) * scale;
  }
  return scale;
}

}  // namespace bdflat::layout
