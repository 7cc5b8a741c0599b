#include "kernels/expected.h"

namespace bdflat {

const char* to_string(ErrorCode code) noexcept {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "invalid_argument";
    case ErrorCode::kIo:
      return "io";
    case ErrorCode::kParse:
      return "parse";
    case ErrorCode::kPolygonFace:
      return "polygon_face";
    case ErrorCode::kInvalidMesh:
      return "invalid_mesh";
    case ErrorCode::kInvalidCones:
      return "invalid_cones";
    case ErrorCode::kNumerical:
      return "numerical";
    case ErrorCode::kInternal:
      return "internal";
  }
  return "unknown";
}

}  // namespace bdflat
