// PLY reader (ASCII, binary little / big endian). Vertex element: x, y, z of any
// scalar type, other properties (normals, colours, lists) skipped by their type.
// Face element: a list named vertex_indices or vertex_index with an integer count and
// integer items; 3 items per face (polygons are an error). Other elements skipped.
// Errors name the element and its index, plus the line (ASCII) or byte offset (binary).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "io/ply_header.h"
#include "io/read_mesh.h"
#include "io/text_scan.h"

namespace bdflat::io {
namespace {

using detail::PlyElement;
using detail::PlyFormat;
using detail::PlyType;

// One value as read: exact integer for integer types, double for all.
struct Value {
  double d = 0;
  int64_t i = 0;
};

class AsciiSource {
 public:
  AsciiSource(std::string_view body, size_t first_line) : body_(body), line_(first_line) {}
  // Returns "" on success, else what went wrong.
  std::string read(PlyType type, Value* v) {
    skip_space();
    if (pos_ >= body_.size()) return "unexpected end of file (truncated)";
    const size_t start = pos_;
    while (pos_ < body_.size() && !std::isspace(static_cast<unsigned char>(body_[pos_]))) ++pos_;
    const std::string_view tok = body_.substr(start, pos_ - start);
    if (detail::is_integer(type)) {
      if (!detail::parse_int(tok, &v->i))
        return "non-numeric or non-integer token " + detail::quote(tok);
      v->d = static_cast<double>(v->i);
    } else if (!detail::parse_double(tok, &v->d)) {
      return "non-numeric token " + detail::quote(tok);
    }
    return "";
  }
  [[nodiscard]] bool at_end() {
    skip_space();
    return pos_ >= body_.size();
  }
  [[nodiscard]] size_t remaining() const { return body_.size() - pos_; }
  [[nodiscard]] size_t line() const { return line_; }
  [[nodiscard]] std::string where(const std::string& source) const {
    return source + ":" + std::to_string(line_);
  }

 private:
  void skip_space() {
    while (pos_ < body_.size() && std::isspace(static_cast<unsigned char>(body_[pos_]))) {
      if (detail::is_line_break(body_, pos_)) ++line_;
      ++pos_;
    }
  }
  std::string_view body_;
  size_t pos_ = 0;
  size_t line_;
};

class BinarySource {
 public:
  BinarySource(std::string_view bytes, size_t offset, bool big_endian)
      : bytes_(bytes),
        pos_(offset),
        swap_(big_endian != (std::endian::native == std::endian::big)) {}
  std::string read(PlyType type, Value* v) {
    const size_t n = detail::type_size(type);
    if (pos_ + n > bytes_.size()) return "unexpected end of file (truncated)";
    unsigned char b[8];
    std::memcpy(b, bytes_.data() + pos_, n);
    if (swap_) {
      for (size_t k = 0; k < n / 2; ++k) std::swap(b[k], b[n - 1 - k]);
    }
    pos_ += n;
    switch (type) {
      case PlyType::kInt8:
        v->i = load<int8_t>(b);  // NOLINT(bugprone-signed-char-misuse): PLY int8 is signed
        break;
      case PlyType::kUint8:
        v->i = load<uint8_t>(b);
        break;
      case PlyType::kInt16:
        v->i = load<int16_t>(b);
        break;
      case PlyType::kUint16:
        v->i = load<uint16_t>(b);
        break;
      case PlyType::kInt32:
        v->i = load<int32_t>(b);
        break;
      case PlyType::kUint32:
        v->i = load<uint32_t>(b);
        break;
      case PlyType::kFloat32:
        v->d = load<float>(b);
        return "";
      case PlyType::kFloat64:
        v->d = load<double>(b);
        return "";
    }
    v->d = static_cast<double>(v->i);
    return "";
  }
  [[nodiscard]] bool at_end() const { return pos_ >= bytes_.size(); }
  [[nodiscard]] size_t remaining() const { return pos_ < bytes_.size() ? bytes_.size() - pos_ : 0; }
  [[nodiscard]] size_t line() const { return 0; }  // no lines in a binary body
  [[nodiscard]] std::string where(const std::string& source) const {
    return source + ": byte offset " + std::to_string(pos_);
  }

 private:
  template <class T>
  static T load(const unsigned char* b) {
    T t;
    std::memcpy(&t, b, sizeof t);
    return t;
  }
  std::string_view bytes_;
  size_t pos_;
  bool swap_;
};

template <class Source>
class BodyReader {
 public:
  BodyReader(Source src, const std::string& source, mesh::Mesh* out, bool triangulate)
      : triangulate_(triangulate), src_(std::move(src)), source_(source), m_(out) {}

  Status element(const PlyElement& el) {
    if (el.name == "vertex") return vertices(el);
    if (el.name == "face") return faces(el);
    for (size_t i = 0; i < el.count; ++i) {
      for (const auto& p : el.properties) {
        if (auto s = skip(p, el, i); !s) return s;
      }
    }
    return ok();
  }
  Status finish() {
    if (!src_.at_end()) return fail("extra data after the last element");
    return ok();
  }

 private:
  Error fail(const std::string& what, ErrorCode code = ErrorCode::kParse) const {
    return make_error(code, src_.where(source_) + ": " + what);
  }
  Status get(PlyType t, Value* v, const PlyElement& el, size_t i) {
    const std::string e = src_.read(t, v);
    if (e.empty()) return ok();
    return fail("element '" + el.name + "' " + std::to_string(i) + ": " + e);
  }
  Status skip(const detail::PlyProperty& p, const PlyElement& el, size_t i) {
    Value v;
    if (!p.is_list) return get(p.type, &v, el, i);
    if (auto s = get(p.count_type, &v, el, i); !s) return s;
    if (v.i < 0)
      return fail("element '" + el.name + "' " + std::to_string(i) + ": negative list length");
    const int64_t n = v.i;
    for (int64_t k = 0; k < n; ++k) {
      if (auto s = get(p.type, &v, el, i); !s) return s;
    }
    return ok();
  }

  Status vertices(const PlyElement& el) {
    int axis_of[3] = {-1, -1, -1};
    for (size_t k = 0; k < el.properties.size(); ++k) {
      const auto& p = el.properties[k];
      const int a = p.name == "x" ? 0 : p.name == "y" ? 1 : p.name == "z" ? 2 : -1;
      if (a >= 0 && !p.is_list) axis_of[a] = static_cast<int>(k);
    }
    if (axis_of[0] < 0 || axis_of[1] < 0 || axis_of[2] < 0) {
      return make_error(ErrorCode::kParse,
                        source_ + ": PLY vertex element lacks scalar x, y, z properties");
    }
    // Every record takes at least one byte, so a count beyond the bytes left (a corrupt or
    // hostile header) reserves no more than the file can hold and ends as "truncated".
    m_->positions.reserve(std::min(el.count, src_.remaining()));
    for (size_t i = 0; i < el.count; ++i) {
      m_->positions.emplace_back();
      for (size_t k = 0; k < el.properties.size(); ++k) {
        const auto& p = el.properties[k];
        const int a = static_cast<int>(k) == axis_of[0]   ? 0
                      : static_cast<int>(k) == axis_of[1] ? 1
                      : static_cast<int>(k) == axis_of[2] ? 2
                                                          : -1;
        if (a < 0) {
          if (auto s = skip(p, el, i); !s) return s;
          continue;
        }
        Value v;
        if (auto s = get(p.type, &v, el, i); !s) return s;
        if (!std::isfinite(v.d))
          return fail("vertex " + std::to_string(i) + " has a NaN/Inf coordinate");
        m_->positions.back()[static_cast<size_t>(a)] = v.d;
      }
      vertex_line.push_back(src_.line());
    }
    return ok();
  }

  Status faces(const PlyElement& el) {
    int idx = -1;
    for (size_t k = 0; k < el.properties.size(); ++k) {
      const auto& p = el.properties[k];
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        idx = static_cast<int>(k);
    }
    if (idx < 0)
      return make_error(ErrorCode::kParse,
                        source_ + ": PLY face element has no vertex_indices list");
    if (!detail::is_integer(el.properties[static_cast<size_t>(idx)].type)) {
      return make_error(ErrorCode::kParse,
                        source_ + ": PLY vertex_indices must have an integer item type");
    }
    m_->faces.reserve(std::min(el.count, src_.remaining()));
    for (size_t i = 0; i < el.count; ++i) {
      for (size_t k = 0; k < el.properties.size(); ++k) {
        const auto& p = el.properties[k];
        if (static_cast<int>(k) != idx) {
          if (auto s = skip(p, el, i); !s) return s;
          continue;
        }
        Value v;
        if (auto s = get(p.count_type, &v, el, i); !s) return s;
        if (v.i > 3 && !triangulate_) {
          return fail("face " + std::to_string(i) + ": polygon face with " + std::to_string(v.i) +
                          " vertices (only triangles are supported)",
                      ErrorCode::kPolygonFace);
        }
        if (v.i < 3) {
          return fail("face " + std::to_string(i) + ": face with " + std::to_string(v.i) +
                      " vertices (need 3)");
        }
        const auto n = static_cast<size_t>(v.i);
        corners_.resize(n);
        for (size_t c = 0; c < n; ++c) {
          if (auto s = get(p.type, &v, el, i); !s) return s;
          if (v.i < 0 || v.i > INT32_MAX)
            return fail("face " + std::to_string(i) + ": invalid vertex index " +
                        std::to_string(v.i));
          corners_[c] = static_cast<mesh::Index>(v.i);
        }
        if (n > 3) {
          ++polygons;
          max_polygon = std::max(max_polygon, n);
        }
        for (size_t q = 1; q + 1 < n; ++q) {
          m_->faces.push_back({corners_[0], corners_[q], corners_[q + 1]});
          face_element.push_back(i);
          face_line.push_back(src_.line());
        }
      }
    }
    return ok();
  }

 public:
  size_t polygons = 0;
  size_t max_polygon = 0;
  std::vector<size_t> face_element;  // per triangle: index of its face element
  std::vector<size_t> face_line;     // per triangle: ASCII line (0 for binary)
  std::vector<size_t> vertex_line;   // per vertex: ASCII line (0 for binary)

 private:
  bool triangulate_ = false;
  std::vector<mesh::Index> corners_;
  Source src_;
  const std::string& source_;
  mesh::Mesh* m_;
};

template <class Source>
Expected<mesh::Mesh> read_body(Source src,
                               const detail::PlyHeader& h,
                               const std::string& source,
                               bool triangulate,
                               SourceMap* map) {
  mesh::Mesh m;
  m.source = source;
  BodyReader<Source> reader(std::move(src), source, &m, triangulate);
  bool have_vertex = false, have_face = false;
  for (const auto& el : h.elements) {
    have_vertex |= el.name == "vertex";
    have_face |= el.name == "face";
    if (auto s = reader.element(el); !s) return s.error();
  }
  if (!have_vertex)
    return make_error(ErrorCode::kParse, source + ": PLY file has no vertex element");
  if (!have_face) return make_error(ErrorCode::kParse, source + ": PLY file has no face element");
  if (auto s = reader.finish(); !s) return s.error();
  if (reader.polygons != 0)
    m.warnings.push_back(detail::polygon_warning(source, reader.polygons, reader.max_polygon));
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (mesh::Index v : m.faces[f]) {
      if (v >= m.num_vertices()) {
        return make_error(ErrorCode::kParse,
                          source + ": face " + std::to_string(reader.face_element[f]) +
                              ": vertex index " + std::to_string(v) + " out of range [0, " +
                              std::to_string(m.num_vertices()) + ")");
      }
    }
  }
  if (map != nullptr && !reader.face_line.empty() && reader.face_line[0] != 0) {
    map->vertex_line = std::move(reader.vertex_line);
    map->face_line = std::move(reader.face_line);
  }
  return m;
}

}  // namespace

Expected<mesh::Mesh> parse_ply(std::string_view bytes,
                               const std::string& source,
                               const ReadOptions& options,
                               SourceMap* map) {
  if (map != nullptr) *map = SourceMap{};
  auto h = detail::parse_ply_header(bytes, source);
  if (!h) return h.error();
  const size_t off = std::min(h->body_offset, bytes.size());
  const bool tri = options.triangulate_polygons;
  if (h->format == PlyFormat::kAscii)
    return read_body(AsciiSource(bytes.substr(off), h->body_line), *h, source, tri, map);
  return read_body(BinarySource(bytes, off, h->format == PlyFormat::kBinaryBigEndian), *h, source,
                   tri, map);
}

}  // namespace bdflat::io
