// Wavefront OBJ reader: `v x y z [w]`, `vt u v [w]`, `f` with corners `v`, `v/vt`,
// `v/vt/vn`, `v//vn` (1-based, negative = relative to the current count). Ignored:
// `vn`, `vp`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`, comments; other keywords
// are ignored with a warning. Index ranges are checked after the whole file is read
// (forward references are allowed), with the face's line in the message.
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
using mesh::Index;
using mesh::Mesh;

constexpr int64_t kNoIndex = INT64_MIN;

bool is_ignored_keyword(std::string_view k) {
  return k == "vn" || k == "vp" || k == "o" || k == "g" || k == "s" || k == "usemtl" ||
         k == "mtllib" || k == "l" || k == "p" || k == "maplib" || k == "usemap" ||
         k == "shadow_obj" || k == "trace_obj";
}

struct ObjParser {
  explicit ObjParser(const std::string& src) : source(src) {}
  const std::string& source;
  Mesh mesh;
  std::vector<size_t> face_line;               // line of each face
  std::vector<size_t> vertex_line;             // line of each vertex
  std::vector<std::array<int64_t, 3>> raw_v;   // per face: 0-based position indices (unchecked)
  std::vector<std::array<int64_t, 3>> raw_vt;  // per face: 0-based vt indices or kNoIndex
  size_t faces_with_vt = 0;
  size_t unknown_keywords = 0;
  bool triangulate = false;
  size_t polygons = 0;  // faces with > 3 vertices, fan-triangulated
  size_t max_polygon = 0;
  std::vector<int64_t> corner_v, corner_vt;  // scratch

  Error err(size_t line, const std::string& what, ErrorCode code = ErrorCode::kParse) const {
    return error_at(code, source, line, what);
  }

  // 1-based or negative OBJ index -> 0-based; false if 0 or not an integer.
  static bool resolve(std::string_view tok, size_t count, int64_t* out) {
    int64_t i = 0;
    if (!detail::parse_int(tok, &i) || i == 0) return false;
    *out = i > 0 ? i - 1 : static_cast<int64_t>(count) + i;
    return true;
  }

  Status vertex(const std::vector<std::string_view>& tok, size_t line) {
    if (tok.size() < 4)
      return err(line, "vertex needs 3 coordinates, got " + std::to_string(tok.size() - 1));
    mesh::Vec3 p{};
    for (size_t i = 0; i < 3; ++i) {
      if (!detail::parse_double(tok[i + 1], &p[i]))
        return err(line, "non-numeric coordinate " + quote(tok[i + 1]));
      if (!std::isfinite(p[i])) {
        return err(line, "vertex " + std::to_string(mesh.positions.size() + 1) +
                             " has a NaN/Inf coordinate " + quote(tok[i + 1]));
      }
    }
    mesh.positions.push_back(p);
    vertex_line.push_back(line);
    return ok();
  }

  Status texcoord(const std::vector<std::string_view>& tok, size_t line) {
    if (tok.size() < 3)
      return err(line, "vt needs 2 coordinates, got " + std::to_string(tok.size() - 1));
    mesh::Vec2 uv{};
    for (size_t i = 0; i < 2; ++i) {
      if (!detail::parse_double(tok[i + 1], &uv[i]) || !std::isfinite(uv[i])) {
        return err(line, "invalid texture coordinate " + quote(tok[i + 1]));
      }
    }
    mesh.uvs.push_back(uv);
    return ok();
  }

  Status face(const std::vector<std::string_view>& tok, size_t line) {
    const size_t n = tok.size() - 1;
    if (n > 3 && !triangulate) {
      return err(
          line,
          "polygon face with " + std::to_string(n) + " vertices (only triangles are supported)",
          ErrorCode::kPolygonFace);
    }
    if (n < 3) return err(line, "face with " + std::to_string(n) + " vertices (need 3)");
    std::vector<int64_t>& v = corner_v;
    std::vector<int64_t>& vt = corner_vt;
    v.assign(n, 0);
    vt.assign(n, kNoIndex);
    size_t with_vt = 0;
    for (size_t c = 0; c < n; ++c) {
      const std::string_view corner = tok[c + 1];
      const size_t s1 = corner.find('/');
      const std::string_view vs = corner.substr(0, s1);
      if (!resolve(vs, mesh.positions.size(), &v[c]))
        return err(line, "invalid vertex index " + quote(corner));
      if (s1 != std::string_view::npos) {
        const std::string_view rest = corner.substr(s1 + 1);
        const std::string_view ts = rest.substr(0, rest.find('/'));
        if (!ts.empty()) {
          if (!resolve(ts, mesh.uvs.size(), &vt[c]))
            return err(line, "invalid texture index " + quote(corner));
          ++with_vt;
        }
      }
    }
    if (with_vt != 0 && with_vt != n)
      return err(line, "face gives texture indices on only some corners");
    if (n > 3) {
      ++polygons;
      max_polygon = std::max(max_polygon, n);
    }
    for (size_t k = 1; k + 1 < n; ++k) {  // fan v0 v_k v_k+1 (just the triangle when n = 3)
      if (with_vt != 0) ++faces_with_vt;
      raw_v.push_back({v[0], v[k], v[k + 1]});
      raw_vt.push_back({vt[0], vt[k], vt[k + 1]});
      face_line.push_back(line);
    }
    return ok();
  }

  Status finish() {
    const auto nv = static_cast<int64_t>(mesh.positions.size());
    const auto nt = static_cast<int64_t>(mesh.uvs.size());
    if (faces_with_vt != 0 && faces_with_vt != raw_v.size()) {
      for (size_t f = 0; f < raw_vt.size(); ++f) {
        if (raw_vt[f][0] == kNoIndex)
          return err(face_line[f], "face without texture indices (others have them)");
      }
    }
    mesh.faces.resize(raw_v.size());
    if (faces_with_vt != 0) mesh.face_uvs.resize(raw_v.size());
    for (size_t f = 0; f < raw_v.size(); ++f) {
      for (size_t c = 0; c < 3; ++c) {
        if (raw_v[f][c] < 0 || raw_v[f][c] >= nv) {
          return err(face_line[f], "vertex index " + std::to_string(raw_v[f][c] + 1) +
                                       " out of range (the file has " + std::to_string(nv) +
                                       " vertices)");
        }
        mesh.faces[f][c] = static_cast<Index>(raw_v[f][c]);
        if (faces_with_vt == 0) continue;
        if (raw_vt[f][c] < 0 || raw_vt[f][c] >= nt) {
          return err(face_line[f], "texture index " + std::to_string(raw_vt[f][c] + 1) +
                                       " out of range (the file has " + std::to_string(nt) +
                                       " vt)");
        }
        mesh.face_uvs[f][c] = static_cast<Index>(raw_vt[f][c]);
      }
    }
    if (faces_with_vt == 0) mesh.uvs.clear();
    if (polygons != 0)
      mesh.warnings.push_back(detail::polygon_warning(source, polygons, max_polygon));
    if (unknown_keywords != 0) {
      mesh.warnings.push_back(source + ": " + std::to_string(unknown_keywords) +
                              " lines with unknown keywords ignored");
    }
    return ok();
  }
};

}  // namespace

Expected<mesh::Mesh> parse_obj(std::string_view text,
                               const std::string& source,
                               const ReadOptions& options,
                               SourceMap* map) {
  if (map != nullptr) *map = SourceMap{};
  if (auto s = detail::check_text(text, source, "OBJ"); !s) return s.error();
  ObjParser p(source);
  p.triangulate = options.triangulate_polygons;
  p.mesh.source = source;
  detail::LineCursor cursor(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  while (cursor.next(&line)) {
    detail::split_tokens(line, &tok);
    if (tok.empty()) continue;
    const size_t ln = cursor.line_number();
    Status s = ok();
    if (tok[0] == "v") {
      s = p.vertex(tok, ln);
    } else if (tok[0] == "vt") {
      s = p.texcoord(tok, ln);
    } else if (tok[0] == "f") {
      s = p.face(tok, ln);
    } else if (!is_ignored_keyword(tok[0])) {
      ++p.unknown_keywords;
    }
    if (!s) return detail::note_truncation(s.error(), text, cursor);
  }
  if (auto s = p.finish(); !s) return s.error();
  if (map != nullptr) {
    map->vertex_line = std::move(p.vertex_line);
    map->face_line = std::move(p.face_line);
  }
  return std::move(p.mesh);
}

}  // namespace bdflat::io
