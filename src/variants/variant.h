// The five variants of [CLW16 §8.1] and the per-triangle distortion bounds of [CLW16 §6.1
// Eq. 6-8, §6.2.3]. A bound is stored squared (Ca ≥ σa², Cb ≤ σb², CK ≥ K²); "none" is
// Ca = CK = +inf, Cb = 0. Invariant of a merged bound: the tighter of two bounds wins.
#pragma once

#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::variants {

enum class Variant {
  kV1,  // min max_i τ_i, τ = max(σa², 1/σb²); no default bounds
  kV2,  // min Σ w_i β_i, β = σa² + 1/σb²; Ca = 20², Cb = 1/20², CK = 20²
  kV3,  // min Σ w_i ‖M_i − I‖²_F (Green–Lagrange); bounds as V2
  kV4,  // min max_i |η_i|; Cb = 1
  kV5,  // min Σ w_i ((A−A0)² + 4|η−η0|²) vs. a reference map; Ca = 3.5², Cb = 1/3.5²
};
const char* to_string(Variant v) noexcept;                    // "v1" ... "v5"
std::optional<Variant> parse_variant(std::string_view text);  // "v1".."v5" (case-insensitive)

inline constexpr double kNoUpperBound = std::numeric_limits<double>::infinity();

// Squared bounds of one triangle.
struct FaceBounds {
  double max_sigma_a_sq = kNoUpperBound;  // Ca: σa² ≤ Ca (+inf = none)      [Eq. 6]
  double min_sigma_b_sq = 0.0;            // Cb: σb² ≥ Cb (0 = none)         [Eq. 7]
  double max_k_sq = kNoUpperBound;        // CK: K² ≤ CK (+inf = none, > 1)  [Eq. 8]

  [[nodiscard]] bool has_sigma_a() const { return max_sigma_a_sq < kNoUpperBound; }
  [[nodiscard]] bool has_sigma_b() const { return min_sigma_b_sq > 0.0; }
  [[nodiscard]] bool has_k() const { return max_k_sq < kNoUpperBound; }
  // Ca > 0, Cb ≥ 0, CK > 1, Cb ≤ Ca (non-empty), no NaN.
  [[nodiscard]] Status validate() const;
};

// The bounds a variant keeps by default [CLW16 §8.1].
[[nodiscard]] FaceBounds default_bounds(Variant v);
// Component-wise tighter bound: min Ca, max Cb, min CK.
[[nodiscard]] FaceBounds tighter(const FaceBounds& a, const FaceBounds& b);

// User bounds: one global bound plus optional per-face bounds (empty or one per face).
struct BoundSpec {
  FaceBounds global;                 // applies to every face
  std::vector<FaceBounds> per_face;  // empty, or size = number of faces
};

// Effective per-face bounds: default_bounds(v) ∩ spec.global ∩ spec.per_face[f].
// Errors (kInvalidArgument) name the face whose bounds are empty or invalid.
[[nodiscard]] Expected<std::vector<FaceBounds>> effective_bounds(Variant v,
                                                                 const BoundSpec& spec,
                                                                 int num_faces);

}  // namespace bdflat::variants
