// Reader of the per-face bounds file (format in face_bounds_file.h).
#include "pipeline/face_bounds_file.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/text_scan.h"

namespace bdflat::pipeline {
namespace {

// "-" → none (returns true, *has = false); a finite number > 0 → *value (a subnormal too:
// strtod's ERANGE then only says that digits were lost).
bool parse_bound(const std::string& tok, double* value, bool* has) {
  if (tok == "-") {
    *has = false;
    return true;
  }
  char* end = nullptr;
  *value = std::strtod(tok.c_str(), &end);
  *has = true;
  return end != tok.c_str() && *end == '\0' && std::isfinite(*value) && *value > 0;
}

}  // namespace

Expected<double> squared_bound(double x,
                               BoundKind kind,
                               std::string_view name,
                               std::string_view shown) {
  const bool k = kind == BoundKind::kMaxK, is_max = kind != BoundKind::kMinSigma;
  if (!(x > (k ? 1.0 : 0.0))) {  // NaN too
    return make_error(ErrorCode::kInvalidArgument,
                      std::string(name) + (k ? " must be > 1" : " must be > 0"));
  }
  const double sq = x * x;
  if (is_max ? sq == 0.0 : std::isinf(sq)) {
    return make_error(ErrorCode::kInvalidArgument, std::string(name) + " " + std::string(shown) +
                                                       ": no face can meet it (its square " +
                                                       (is_max ? "underflows to 0" : "overflows") +
                                                       " in double precision)");
  }
  return sq;
}

Expected<std::vector<variants::FaceBounds>> parse_face_bounds(std::string_view text,
                                                              const std::string& source,
                                                              int num_faces) {
  std::vector<variants::FaceBounds> out(static_cast<size_t>(num_faces));
  // Lines and tokens as the mesh and cone readers split them ("\n", "\r\n" or a lone "\r").
  io::detail::LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> views;
  auto fail = [&](const std::string& what) {
    return io::detail::error_at(ErrorCode::kParse, source, cursor.line_number(), what);
  };
  while (cursor.next(&line)) {
    io::detail::split_tokens(line, &views);
    const std::vector<std::string> tok(views.begin(), views.end());
    if (tok.empty()) continue;
    if (tok.size() != 4) return fail("expected 'face max_sigma min_sigma max_k' ('-' = none)");
    char* end = nullptr;
    const long f = std::strtol(tok[0].c_str(), &end, 10);
    if (*end != '\0' || f < 0 || f >= num_faces) {
      return fail("face index '" + tok[0] + "' not in [0, " + std::to_string(num_faces) + ")");
    }
    double v[3] = {0, 0, 0};
    bool has[3] = {false, false, false};
    for (size_t k = 0; k < 3; ++k) {
      if (!parse_bound(tok[k + 1], &v[k], &has[k])) {
        return fail("bound '" + tok[k + 1] + "' is not '-' or a number > 0");
      }
    }
    variants::FaceBounds& b = out[static_cast<size_t>(f)];
    double* squares[3] = {&b.max_sigma_a_sq, &b.min_sigma_b_sq, &b.max_k_sq};
    constexpr BoundKind kKinds[3] = {BoundKind::kMaxSigma, BoundKind::kMinSigma, BoundKind::kMaxK};
    for (size_t k = 0; k < 3; ++k) {
      if (!has[k]) continue;
      auto sq = squared_bound(v[k], kKinds[k], k == 2 ? "max K" : "bound", "'" + tok[k + 1] + "'");
      if (!sq) return fail(sq.error().message);
      *squares[k] = *sq;
    }
    if (auto st = b.validate(); !st) return fail(st.error().message);
  }
  return out;
}

Expected<std::vector<variants::FaceBounds>> read_face_bounds(const std::string& path,
                                                             int num_faces) {
  auto text = io::detail::read_file(path);
  if (!text) return text.error();
  return parse_face_bounds(*text, path, num_faces);
}

}  // namespace bdflat::pipeline
