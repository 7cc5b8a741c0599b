// Per-triangle metric math on squared edge lengths [CLW16 §3.2, §4.2, §4.3, App. A]:
// the linear map from new squared lengths l1 to the metric coordinates (A, Re η, Im η),
// the distortion measures of Eq. 1-3 and §3.2.1, and the Q³ cone forms of the bounds.
// Invariant: at l1 = l0, A = 1 and η = 0; A and η are linear in l1 for a fixed l0.
//
// Chart convention (fixed for every function here; it decides the phase of η):
//   l[k] is the squared length of the edge OPPOSITE corner k (face_edges[f][k] in
//   mesh/mesh.h), i.e. (a, b, c) = (l[0], l[1], l[2]) of [CLW16 §4.3]. The original
//   triangle is placed with corner 1 at (0,0), corner 2 at (sqrt(l0[0]), 0) and corner 0
//   in the upper half plane (counter-clockwise 0,1,2). M = Jᵀ J is the pullback metric in
//   this chart, M = A·I + 2·[[Re η, Im η], [Im η, −Re η]] [CLW16 §3.2.1], so
//   Re η = (M11 − M22)/4, Im η = M12/2. With this chart the App. A formulas hold verbatim
//   (𝓕 of App. A = T = 4·Area(l0)). |η|, A and every distortion measure are chart-free.
#pragma once

#include <array>
#include <cmath>

namespace bdflat::metric {

using Sq3 = std::array<double, 3>;  // squared lengths, entry k opposite corner k
using Vec3d = std::array<double, 3>;

inline constexpr double dot3(const Vec3d& u, const Vec3d& v) {
  return u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
}

// T² = 2ab + 2ac + 2bc − a² − b² − c² = 16·Area² [CLW16 §4.3], evaluated with error-free
// products/sums (fma) so that it is accurate to a few ulps relative to itself even for
// slivers whose squared lengths are exact. Negative iff the (strict) triangle inequality
// fails for the lengths sqrt(l); zero for a degenerate triangle.
[[nodiscard]] double t_squared(const Sq3& l);

// The linear maps l1 ↦ A, l1 ↦ Re η, l1 ↦ Im η for a triangle with original squared
// lengths l0 [CLW16 §4.3 (A) and App. A (η)]:
//   A    = ( (−a0+b0+c0) a1 + (a0−b0+c0) b1 + (a0+b0−c0) c1 ) / T²
//   Re η = (a0b0 + a0c0 − (b0−c0)²)/(2 a0 T²) a1 + (−a0+b0−c0)/(2T²) b1 + (−a0−b0+c0)/(2T²) c1
//   Im η = (b0−c0)/(2 a0 T) a1 − 1/(2T) b1 + 1/(2T) c1,     T = sqrt(T²(l0)).
// So A(l1) = dot3(A, l1), Re η = dot3(re, l1), Im η = dot3(im, l1).
struct LinearMetricMap {
  Vec3d A{};          // coefficients of A(l1)
  Vec3d re{};         // coefficients of Re η(l1)
  Vec3d im{};         // coefficients of Im η(l1)
  double t_sq = 0.0;  // T²(l0) = 16·Area(l0)², > 0 for a valid original triangle
  // Unnormalized numerators, used by metric_coords() for accuracy on slivers:
  //   A = dot(a_num, l1)/T²,  Im η = dot(im_num, l1)/(2 a0 T),  Re η = (a1/a0 − A)/2.
  Vec3d a_num{};    // (−a0+b0+c0, a0−b0+c0, a0+b0−c0), each summed error-free
  Vec3d im_num{};   // (b0−c0, −a0, a0)
  double a0 = 0.0;  // l0[0]
  double t = 0.0;   // T = sqrt(T²)
};

// Requires t_squared(l0) > 0 (check with is_valid_triangle first); otherwise returns a
// map with t_sq = T²(l0) <= 0 and non-finite coefficients.
[[nodiscard]] LinearMetricMap linear_metric_map(const Sq3& l0);

// The metric coordinates at l1 [CLW16 §3.2.1]: A = ‖J‖²_F/2, η = conj(f_z)·f_z̄.
struct MetricCoords {
  double A = 1.0;
  double re = 0.0;  // Re η
  double im = 0.0;  // Im η
  [[nodiscard]] double eta_abs() const { return std::hypot(re, im); }
};

// Evaluates the three dot products with a compensated (fma) dot product: for slivers the
// terms cancel by a factor ~1/sin²(min angle) and plain summation would lose those digits.
[[nodiscard]] MetricCoords metric_coords(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] MetricCoords metric_coords(const Sq3& l0, const Sq3& l1);

// |η|² from the chart-free symmetric formula of [CLW16 §4.3]:
//   T⁴|η|² = b0c0 a1² + a0c0 b1² + a0b0 c1² + c0(c0−a0−b0) a1b1 + b0(b0−a0−c0) a1c1
//            + a0(a0−b0−c0) b1c1.
// (Independent of the chart; used by tests and as a cross-check.)
[[nodiscard]] double eta_abs_sq_symmetric(const Sq3& l0, const Sq3& l1);

// All distortion measures of the affine map from triangle l0 to triangle l1
// [CLW16 Eq. 1-3, §3.1, §3.2.1, §6.2.3]. Valid only if `valid` (M positive definite:
// A > 2|η|, equivalently T²(l1) > 0); otherwise sigma_b, K, k, tau, beta are +inf / NaN-free
// sentinels as documented per field.
struct Distortion {
  double A = 1.0;           // (σa² + σb²)/2
  double re = 0.0;          // Re η (chart above)
  double im = 0.0;          // Im η
  double eta_abs = 0.0;     // |η| = (σa² − σb²)/4
  double sigma_a_sq = 1.0;  // σa² = A + 2|η|                         [Eq. 1]
  double sigma_b_sq = 1.0;  // σb² = A − 2|η|, computed as det(M)/σa²  [Eq. 2]; <= 0 if invalid
  double sigma_a = 1.0;     // largest singular value of J
  double sigma_b = 1.0;     // smallest singular value (0 if invalid)
  double K = 1.0;           // conformal distortion σa/σb              [Eq. 3]; +inf if invalid
  double k = 0.0;    // small dilatation (K−1)/(K+1) = (σa−σb)/(σa+σb) [§3.1]; 1 if invalid
  double tau = 1.0;  // τ = max(σa², 1/σb²)                     [§3.2.1]; +inf if invalid
  double beta = 2.0;  // β = σa² + 1/σb²                         [§3.2.1]; +inf if invalid
  double e_gl = 0.0;  // ‖M − I‖²_F = 2((A−1)² + 4|η|²)          [§6.2.3, E_GL]
  double det = 1.0;   // det M = (σa σb)² = T²(l1)/T²(l0)
  bool valid = true;  // det > 0 and A > 0
};

[[nodiscard]] Distortion distortion(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] Distortion distortion(const Sq3& l0, const Sq3& l1);

// Valid metric test: M positive definite ⇔ A > 2|η| ⇔ strict triangle inequality of l1
// [CLW16 §4.2, §4.3]. Decided on T²(l1) > 0 (exact sign up to the fma evaluation) and all
// l1 > 0.
[[nodiscard]] bool is_valid_triangle(const Sq3& l);

// ---- Cone forms of the bounds [CLW16 §4.2], for an SOCP in the form G x + s = h, s ∈ Q³.
// With x = l1 (the triangle's three squared lengths, in chart order), a ConeRows C gives
//   s = C.h − C.G · l1,   s = (s0, s1, s2) ∈ Q³  ⇔  s0 >= sqrt(s1² + s2²).
// A builder writes G's three rows into the triangle's three edge columns and h as is.
// The sign of s1, s2 is irrelevant for membership; we return s1 = 2 Re η, s2 = 2 Im η.
// A bound that is itself a variable (V1's σa² <= t, σb² >= y) uses C = 0 and adds the
// variable's column to row 0: −1 for t in sigma_a_cone (s0 = t − A), +1 for y in
// sigma_b_cone (s0 = A − y).
struct ConeRows {
  std::array<Vec3d, 3> G{};  // G[r][j]: coefficient of l1[j] in row r
  Vec3d h{};                 // constant term per row
};

// σa² <= Ca  ⇔  (Ca − A, 2Re η, 2Im η) ∈ Q³.   G = [A; −2re; −2im], h = (Ca, 0, 0).
[[nodiscard]] ConeRows sigma_a_cone(const LinearMetricMap& map, double Ca);
// σb² >= Cb  ⇔  (A − Cb, 2Re η, 2Im η) ∈ Q³.   G = [−A; −2re; −2im], h = (−Cb, 0, 0).
[[nodiscard]] ConeRows sigma_b_cone(const LinearMetricMap& map, double Cb);
// K² <= CK (CK > 1 bounds K², e.g. 20²)  ⇔  (A (CK−1)/(CK+1), 2Re η, 2Im η) ∈ Q³.
// G = [−A (CK−1)/(CK+1); −2re; −2im], h = 0.
[[nodiscard]] ConeRows conformal_cone(const LinearMetricMap& map, double CK);
// Positive-definite (valid metric) cone, the closure of A > 2|η|: (A, 2Re η, 2Im η) ∈ Q³.
[[nodiscard]] ConeRows validity_cone(const LinearMetricMap& map);

// ---- Quadratic energies in l1 (for V3/V5 [CLW16 §6.2.3, §8.1]), in the ipm::Problem form
//   f(l1) = ½ l1ᵀ P l1 + qᵀ l1 + c   (P symmetric PSD, full 3x3 block).
struct Quadratic3 {
  std::array<Vec3d, 3> P{};
  Vec3d q{};
  double c = 0.0;
  [[nodiscard]] double operator()(const Sq3& l) const {
    double v = c + dot3(q, l);
    for (int r = 0; r < 3; ++r) v += 0.5 * l[r] * dot3(P[r], l);
    return v;
  }
};
// E_GLD = (A − A0)² + 4|η − η0|² [CLW16 Eq. 10] against reference coordinates (A0, η0) of
// the same chart: P = 2(A Aᵀ + 4 re reᵀ + 4 im imᵀ), q = −2(A0 A + 4 Re η0 re + 4 Im η0 im),
// c = A0² + 4|η0|². With ref = {1, 0, 0} this is Eq. 10's E_GL = ½‖M − I‖²_F
// (Distortion::e_gl is ‖M − I‖²_F, the v3 form of docs/design.md §1, i.e. twice this).
[[nodiscard]] Quadratic3 e_gld_quadratic(const LinearMetricMap& map, const MetricCoords& ref);

// ---- Gradients w.r.t. l1 (closed form; A, η linear so only |η| is nonlinear):
//   ∇|η| = (Re η ∇Re + Im η ∇Im)/|η|  (at η = 0 the subgradient 0 is returned),
//   ∇σa² = ∇A + 2∇|η|,  ∇σb² = ∇A − 2∇|η|,
//   ∇β = ∇σa² − ∇σb²/σb⁴,  ∇τ = ∇ of the active branch (σa² if σa² >= 1/σb²).
[[nodiscard]] Vec3d eta_abs_gradient(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] Vec3d sigma_a_sq_gradient(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] Vec3d sigma_b_sq_gradient(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] Vec3d tau_gradient(const LinearMetricMap& map, const Sq3& l1);
[[nodiscard]] Vec3d beta_gradient(const LinearMetricMap& map, const Sq3& l1);
// ∇E_GL = 4(A−1)∇A + 16(Re η ∇Re + Im η ∇Im)  (E_GL is a convex quadratic in l1).
[[nodiscard]] Vec3d e_gl_gradient(const LinearMetricMap& map, const Sq3& l1);

}  // namespace bdflat::metric
