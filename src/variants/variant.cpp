// Variant names, default bounds [CLW16 §8.1] and the tighter-wins merge of bounds.
#include "variants/variant.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace bdflat::variants {

const char* to_string(Variant v) noexcept {
  switch (v) {
    case Variant::kV1:
      return "v1";
    case Variant::kV2:
      return "v2";
    case Variant::kV3:
      return "v3";
    case Variant::kV4:
      return "v4";
    case Variant::kV5:
      return "v5";
  }
  return "?";
}

std::optional<Variant> parse_variant(std::string_view text) {
  std::string s(text);
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (Variant v : {Variant::kV1, Variant::kV2, Variant::kV3, Variant::kV4, Variant::kV5}) {
    if (s == to_string(v)) return v;
  }
  return std::nullopt;
}

Status FaceBounds::validate() const {
  if (std::isnan(max_sigma_a_sq) || !(max_sigma_a_sq > 0.0)) {
    return make_error(ErrorCode::kInvalidArgument, "max sigma_a^2 must be > 0");
  }
  if (std::isnan(min_sigma_b_sq) || min_sigma_b_sq < 0.0 || std::isinf(min_sigma_b_sq)) {
    return make_error(ErrorCode::kInvalidArgument, "min sigma_b^2 must be finite and >= 0");
  }
  if (std::isnan(max_k_sq) || !(max_k_sq > 1.0)) {
    return make_error(ErrorCode::kInvalidArgument, "max K^2 must be > 1");
  }
  if (min_sigma_b_sq > max_sigma_a_sq) {
    return make_error(ErrorCode::kInvalidArgument,
                      "empty bound set: min sigma_b^2 = " + std::to_string(min_sigma_b_sq) +
                          " > max sigma_a^2 = " + std::to_string(max_sigma_a_sq));
  }
  return ok();
}

FaceBounds default_bounds(Variant v) {
  switch (v) {
    case Variant::kV1:
      return FaceBounds{};
    case Variant::kV2:
    case Variant::kV3:
      return FaceBounds{20.0 * 20.0, 1.0 / (20.0 * 20.0), 20.0 * 20.0};
    case Variant::kV4:
      return FaceBounds{kNoUpperBound, 1.0, kNoUpperBound};
    case Variant::kV5:
      return FaceBounds{3.5 * 3.5, 1.0 / (3.5 * 3.5), kNoUpperBound};
  }
  return FaceBounds{};
}

FaceBounds tighter(const FaceBounds& a, const FaceBounds& b) {
  return FaceBounds{std::min(a.max_sigma_a_sq, b.max_sigma_a_sq),
                    std::max(a.min_sigma_b_sq, b.min_sigma_b_sq), std::min(a.max_k_sq, b.max_k_sq)};
}

Expected<std::vector<FaceBounds>> effective_bounds(Variant v,
                                                   const BoundSpec& spec,
                                                   int num_faces) {
  if (!spec.per_face.empty() && static_cast<int>(spec.per_face.size()) != num_faces) {
    return make_error(ErrorCode::kInvalidArgument,
                      "per-face bounds: " + std::to_string(spec.per_face.size()) + " entries for " +
                          std::to_string(num_faces) + " faces");
  }
  const FaceBounds base = tighter(default_bounds(v), spec.global);
  if (auto st = base.validate(); !st) {
    return make_error(ErrorCode::kInvalidArgument, "global bounds: " + st.error().message);
  }
  std::vector<FaceBounds> out(static_cast<size_t>(num_faces), base);
  for (size_t f = 0; f < spec.per_face.size(); ++f) {
    out[f] = tighter(base, spec.per_face[f]);
    if (auto st = out[f].validate(); !st) {
      return make_error(ErrorCode::kInvalidArgument,
                        "bounds of face " + std::to_string(f) + ": " + st.error().message);
    }
  }
  return out;
}

}  // namespace bdflat::variants
