// ASCII OFF reader: header keyword ([ST][C][N]OFF; counts may follow it on the same
// line), counts `nv nf [ne]`, nv vertex lines (x y z, extra columns such as colours
// ignored), nf face lines `3 i j k` (0-based; extra colour columns ignored). `#`
// comments and blank lines anywhere. Binary OFF and 4OFF/nOFF are rejected.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "io/read_mesh.h"
#include "io/text_scan.h"

namespace bdflat::io {
namespace {

using detail::error_at;
using detail::quote;

bool is_off_keyword(std::string_view k) {
  if (k.size() < 3 || k.substr(k.size() - 3) != "OFF") return false;
  for (char c : k.substr(0, k.size() - 3)) {
    if (c != 'S' && c != 'T' && c != 'C' && c != 'N') return false;
  }
  return true;
}

class OffParser {
 public:
  OffParser(std::string_view text, const std::string& source, bool triangulate, SourceMap* map)
      : text_(text), source_(source), cursor_(text), triangulate_(triangulate), map_(map) {
    if (map_ != nullptr) *map_ = SourceMap{};
  }

  Expected<mesh::Mesh> run() {
    mesh_.source = source_;
    if (auto s = header(); !s) return s.error();
    // A vertex line takes >= 5 bytes ("0 0 0") and a face line >= 7 ("3 0 1 2"): a count
    // beyond what the file can hold reserves no more than that and ends as "truncated".
    mesh_.positions.reserve(std::min(nv_, text_.size() / 5));
    mesh_.faces.reserve(std::min(nf_, text_.size() / 7));
    for (size_t i = 0; i < nv_; ++i) {
      if (auto s = vertex(i); !s) return detail::note_truncation(s.error(), text_, cursor_);
    }
    for (size_t i = 0; i < nf_; ++i) {
      if (auto s = face(i); !s) return detail::note_truncation(s.error(), text_, cursor_);
    }
    if (next_tokens()) {
      return err("extra data after the " + std::to_string(nf_) +
                 " faces declared in the header: " + quote(tok_[0]));
    }
    if (polygons_ != 0)
      mesh_.warnings.push_back(detail::polygon_warning(source_, polygons_, max_polygon_));
    return std::move(mesh_);
  }

 private:
  // Next non-empty line's tokens into tok_; false at end of file.
  bool next_tokens() {
    std::string_view line;
    while (cursor_.next(&line)) {
      detail::split_tokens(line, &tok_);
      if (!tok_.empty()) return true;
    }
    return false;
  }
  Error err(const std::string& what, ErrorCode code = ErrorCode::kParse) const {
    return error_at(code, source_, cursor_.line_number(), what);
  }
  Error eof(const std::string& what) const {
    return error_at(ErrorCode::kParse, source_, cursor_.line_number(),
                    "unexpected end of file (truncated): expected " + what);
  }

  Status header() {
    if (!next_tokens()) return eof("the OFF header");
    if (!is_off_keyword(tok_[0]))
      return err("not an OFF file: first token is " + quote(tok_[0]) + ", expected OFF");
    if (tok_.size() > 1 && tok_[1] == "BINARY") return err("binary OFF is not supported");
    std::vector<std::string_view> counts(tok_.begin() + 1, tok_.end());
    if (counts.empty()) {
      if (!next_tokens()) return eof("the vertex/face counts");
      counts = tok_;
    }
    if (counts.size() < 2) return err("expected counts 'nv nf [ne]' after OFF");
    int64_t nv = 0, nf = 0;
    if (!detail::parse_int(counts[0], &nv) || nv < 0)
      return err("invalid vertex count " + quote(counts[0]));
    if (!detail::parse_int(counts[1], &nf) || nf < 0)
      return err("invalid face count " + quote(counts[1]));
    if (nv > INT32_MAX || nf > INT32_MAX / 3) return err("counts too large for 32-bit indices");
    nv_ = static_cast<size_t>(nv);
    nf_ = static_cast<size_t>(nf);
    return ok();
  }

  Status vertex(size_t i) {
    if (!next_tokens()) return eof(std::to_string(nv_) + " vertices, got " + std::to_string(i));
    if (tok_.size() < 3) return err("vertex " + std::to_string(i) + " needs 3 coordinates");
    mesh::Vec3 p{};
    for (size_t k = 0; k < 3; ++k) {
      if (!detail::parse_double(tok_[k], &p[k]))
        return err("non-numeric coordinate " + quote(tok_[k]));
      if (!std::isfinite(p[k]))
        return err("vertex " + std::to_string(i) + " has a NaN/Inf coordinate " + quote(tok_[k]));
    }
    mesh_.positions.push_back(p);
    if (map_ != nullptr) map_->vertex_line.push_back(cursor_.line_number());
    return ok();
  }

  Status face(size_t i) {
    if (!next_tokens()) return eof(std::to_string(nf_) + " faces, got " + std::to_string(i));
    int64_t n = 0;
    if (!detail::parse_int(tok_[0], &n))
      return err("non-numeric face vertex count " + quote(tok_[0]));
    if (n > 3 && !triangulate_) {
      return err(
          "polygon face with " + std::to_string(n) + " vertices (only triangles are supported)",
          ErrorCode::kPolygonFace);
    }
    if (n < 3) return err("face with " + std::to_string(n) + " vertices (need 3)");
    const auto nn = static_cast<size_t>(n);
    if (tok_.size() < nn + 1)
      return err("face " + std::to_string(i) + " lists fewer than " + std::to_string(n) +
                 " vertex indices");
    corners_.resize(nn);
    for (size_t k = 0; k < nn; ++k) {
      int64_t v = 0;
      if (!detail::parse_int(tok_[k + 1], &v))
        return err("non-numeric vertex index " + quote(tok_[k + 1]));
      if (v < 0 || v >= static_cast<int64_t>(nv_)) {
        return err("vertex index " + std::to_string(v) + " out of range [0, " +
                   std::to_string(nv_) + ")");
      }
      corners_[k] = static_cast<mesh::Index>(v);
    }
    if (nn > 3) {
      ++polygons_;
      max_polygon_ = std::max(max_polygon_, nn);
    }
    for (size_t k = 1; k + 1 < nn; ++k) {
      mesh_.faces.push_back({corners_[0], corners_[k], corners_[k + 1]});
      if (map_ != nullptr) map_->face_line.push_back(cursor_.line_number());
    }
    return ok();
  }

  std::string_view text_;
  const std::string& source_;
  detail::LineCursor cursor_;
  std::vector<std::string_view> tok_;
  mesh::Mesh mesh_;
  size_t nv_ = 0;
  size_t nf_ = 0;
  bool triangulate_ = false;
  size_t polygons_ = 0;
  size_t max_polygon_ = 0;
  std::vector<mesh::Index> corners_;
  SourceMap* map_ = nullptr;
};

}  // namespace

Expected<mesh::Mesh> parse_off(std::string_view text,
                               const std::string& source,
                               const ReadOptions& options,
                               SourceMap* map) {
  if (auto s = detail::check_text(text, source, "OFF"); !s) return s.error();
  return OffParser(text, source, options.triangulate_polygons, map).run();
}

}  // namespace bdflat::io
