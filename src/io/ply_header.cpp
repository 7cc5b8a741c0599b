// PLY header parser: `ply`, `format <ascii|binary_little_endian|binary_big_endian> 1.0`,
// `comment`/`obj_info` lines, `element <name> <count>`, `property <type> <name>`,
// `property list <count type> <item type> <name>`, `end_header`.
#include "io/ply_header.h"

#include <cstdint>

#include "io/text_scan.h"

namespace bdflat::io::detail {

const char* to_string(PlyType type) noexcept {
  switch (type) {
    case PlyType::kInt8:
      return "int8";
    case PlyType::kUint8:
      return "uint8";
    case PlyType::kInt16:
      return "int16";
    case PlyType::kUint16:
      return "uint16";
    case PlyType::kInt32:
      return "int32";
    case PlyType::kUint32:
      return "uint32";
    case PlyType::kFloat32:
      return "float32";
    case PlyType::kFloat64:
      return "float64";
  }
  return "?";
}

const char* to_string(PlyFormat format) noexcept {
  switch (format) {
    case PlyFormat::kAscii:
      return "ascii";
    case PlyFormat::kBinaryLittleEndian:
      return "binary_little_endian";
    case PlyFormat::kBinaryBigEndian:
      return "binary_big_endian";
  }
  return "?";
}

size_t type_size(PlyType type) noexcept {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool is_integer(PlyType type) noexcept {
  return type != PlyType::kFloat32 && type != PlyType::kFloat64;
}

namespace {

bool parse_type(std::string_view s, PlyType* t) {
  struct Name {
    const char* a;
    const char* b;
    PlyType type;
  };
  static const Name kNames[] = {
      {"char", "int8", PlyType::kInt8},        {"uchar", "uint8", PlyType::kUint8},
      {"short", "int16", PlyType::kInt16},     {"ushort", "uint16", PlyType::kUint16},
      {"int", "int32", PlyType::kInt32},       {"uint", "uint32", PlyType::kUint32},
      {"float", "float32", PlyType::kFloat32}, {"double", "float64", PlyType::kFloat64},
  };
  for (const Name& n : kNames) {
    if (s == n.a || s == n.b) {
      *t = n.type;
      return true;
    }
  }
  return false;
}

Status parse_property(const std::vector<std::string_view>& tok,
                      PlyElement* el,
                      const std::string& source,
                      size_t line) {
  auto err = [&](const std::string& what) {
    return error_at(ErrorCode::kParse, source, line, what);
  };
  PlyProperty p;
  if (tok.size() >= 2 && tok[1] == "list") {
    if (tok.size() != 5) return err("expected 'property list <count type> <item type> <name>'");
    if (!parse_type(tok[2], &p.count_type) || !is_integer(p.count_type)) {
      return err("invalid list count type " + quote(tok[2]));
    }
    if (!parse_type(tok[3], &p.type)) return err("unknown property type " + quote(tok[3]));
    p.is_list = true;
    p.name = std::string(tok[4]);
  } else {
    if (tok.size() != 3) return err("expected 'property <type> <name>'");
    if (!parse_type(tok[1], &p.type)) return err("unknown property type " + quote(tok[1]));
    p.name = std::string(tok[2]);
  }
  el->properties.push_back(std::move(p));
  return ok();
}

}  // namespace

Expected<PlyHeader> parse_ply_header(std::string_view bytes, const std::string& source) {
  LineCursor cursor(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  auto err = [&](const std::string& what) {
    return error_at(ErrorCode::kParse, source, cursor.line_number(), what);
  };
  if (!cursor.next(&line) || line != "ply") return err("not a PLY file (first line must be 'ply')");
  PlyHeader h;
  bool have_format = false;
  while (true) {
    if (!cursor.next(&line)) return err("unexpected end of file in the PLY header (no end_header)");
    split_tokens(line, &tok);
    if (tok.empty()) continue;
    if (tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() != 3) return err("expected 'format <type> 1.0'");
      if (tok[1] == "ascii") {
        h.format = PlyFormat::kAscii;
      } else if (tok[1] == "binary_little_endian") {
        h.format = PlyFormat::kBinaryLittleEndian;
      } else if (tok[1] == "binary_big_endian") {
        h.format = PlyFormat::kBinaryBigEndian;
      } else {
        return err("unknown PLY format " + quote(tok[1]));
      }
      if (tok[2] != "1.0") return err("unsupported PLY version " + quote(tok[2]) + " (only 1.0)");
      have_format = true;
    } else if (tok[0] == "element") {
      int64_t n = 0;
      if (tok.size() != 3 || !parse_int(tok[2], &n) || n < 0)
        return err("expected 'element <name> <count>'");
      h.elements.push_back(PlyElement{std::string(tok[1]), static_cast<size_t>(n), {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) return err("property before any element");
      if (auto s = parse_property(tok, &h.elements.back(), source, cursor.line_number()); !s)
        return s.error();
    } else {
      return err("unknown PLY header line " + quote(tok[0]));
    }
  }
  if (!have_format) return err("PLY header has no format line");
  h.body_offset = cursor.offset();
  h.body_line = cursor.line_number() + 1;
  return h;
}

}  // namespace bdflat::io::detail
