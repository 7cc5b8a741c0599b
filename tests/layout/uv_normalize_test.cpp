// layout::normalize_uvs: the longer side spans [0, 1], the aspect ratio is kept.
#include "layout/uv_normalize.h"

#include <doctest/doctest.h>

#include <vector>

using bdflat::mesh::Vec2;

TEST_CASE("layout.normalize_uvs.fits_the_unit_square_keeping_aspect") {
  std::vector<Vec2> uv{{10, -5}, {175.7, -5}, {10, 40}, {92.85, 17.5}};
  const double scale = bdflat::layout::normalize_uvs(&uv);
  CHECK(scale == doctest::Approx(1.0 / 165.7));
  CHECK(uv[0][0] == 0.0);
  CHECK(uv[0][1] == 0.0);
  CHECK(uv[1][0] == doctest::Approx(1.0));
  CHECK(uv[2][1] == doctest::Approx(45.0 / 165.7));  // height / width kept
  CHECK(uv[3][0] == doctest::Approx(0.5));
  CHECK(uv[3][1] == doctest::Approx(22.5 / 165.7));
}

TEST_CASE("layout.normalize_uvs.degenerate_sets") {
  std::vector<Vec2> none;
  CHECK(bdflat::layout::normalize_uvs(&none) == 1.0);
  std::vector<Vec2> one{{3, 4}};
  CHECK(bdflat::layout::normalize_uvs(&one) == 1.0);
  CHECK(one[0][0] == 0.0);
  CHECK(one[0][1] == 0.0);
}
