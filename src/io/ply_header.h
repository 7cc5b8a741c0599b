// PLY header model and parser (internal to io/): format, elements in file order with
// their properties (scalar or list), and where the body starts.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "kernels/expected.h"

namespace bdflat::io::detail {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };
enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

const char* to_string(PlyType type) noexcept;
const char* to_string(PlyFormat format) noexcept;
size_t type_size(PlyType type) noexcept;
bool is_integer(PlyType type) noexcept;

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;  // scalar type, or list item type
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;  // list length type
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body_offset = 0;  // first byte after the end_header line
  size_t body_line = 0;    // 1-based line number where an ASCII body starts
};

// Errors (kParse) read "source:line: what".
Expected<PlyHeader> parse_ply_header(std::string_view bytes, const std::string& source);

}  // namespace bdflat::io::detail
