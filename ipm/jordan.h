// The Jordan product of one second-order cone block [Vandenberghe 2010, §2]:
// (u o v)_0 = u'v, (u o v)_i = u_0 v_i + v_0 u_i (i >= 1). Shared by ConeSet::product and
// the fused scaled products of NtScaling.
#pragma once

#include <cstdint>

namespace bdflat::ipm {

inline void soc_jordan_product(const double* u, const double* v, double* w, int32_t n) {
  double dot = 0.0;
  for (int32_t i = 0; i < n; ++i) dot += u[i] * v[i];
  for (int32_t i = 1; i < n; ++i) w[i] = u[0] * v[i] + v[0] * u[i];
  w[0] = dot;
}

}  // namespace bdflat::ipm
