// Error-free transformations (TwoSum, TwoProduct via fma) and the compensated dot
// product Dot2 of Ogita, Rump & Oishi 2005, used to evaluate the per-triangle metric
// quantities accurately on slivers. Invariant: two_sum / two_prod return (s, e) with
// s + e == exact result (barring overflow).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace bdflat::metric::detail {

struct DD {
  double hi;
  double lo;
};

// Knuth's TwoSum: hi = fl(a + b), hi + lo = a + b exactly.
inline DD two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}

// hi = fl(a b), hi + lo = a b exactly (fma).
inline DD two_prod(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}

// a + b + c with one final rounding of the error terms (error ~ ε|result| + ε²Σ|x|).
inline double sum3(double a, double b, double c) {
  const DD s1 = two_sum(a, b);
  const DD s2 = two_sum(s1.hi, c);
  return s2.hi + (s1.lo + s2.lo);
}

// Dot2: Σ x_i y_i as if computed in twice the working precision, then rounded.
inline double dot2(const std::array<double, 3>& x, const std::array<double, 3>& y) {
  DD p = two_prod(x[0], y[0]);
  double s = p.lo;
  for (size_t i = 1; i < 3; ++i) {
    const DD h = two_prod(x[i], y[i]);
    const DD q = two_sum(p.hi, h.hi);
    p.hi = q.hi;
    s += q.lo + h.lo;
  }
  return p.hi + s;
}

}  // namespace bdflat::metric::detail
