// Expected<T>: a value or an Error, for bad input and setup failures (docs/design.md §4,
// kind 2). Solver outcomes are not errors: they are status enums in results.
// Migrate to std::expected under C++23.
#pragma once

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace bdflat {

enum class ErrorCode {
  kInvalidArgument,  // a setting or argument out of range
  kIo,               // file missing, unreadable, or unwritable
  kParse,            // malformed or truncated file
  kPolygonFace,      // a face with more than 3 vertices (the readers can fan-triangulate)
  kInvalidMesh,      // non-manifold, non-orientable, degenerate, ...
  kInvalidCones,     // cone file malformed, missing vertices, Gauss-Bonnet violated
  kNumerical,        // factorization or solve failed (e.g. out of memory)
  kInternal,         // a broken invariant detected at run time
};

const char* to_string(ErrorCode code) noexcept;

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;  // says what is wrong and where (file:line, vertex, face)
};

template <class T>
class [[nodiscard]] Expected {
 public:
  Expected(T value) : data_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Expected(Error error) : data_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool has_value() const noexcept { return data_.index() == 0; }
  explicit operator bool() const noexcept { return has_value(); }

  T& value() & {
    assert(has_value());
    return std::get<0>(data_);
  }
  const T& value() const& {
    assert(has_value());
    return std::get<0>(data_);
  }
  T&& value() && {
    assert(has_value());
    return std::get<0>(std::move(data_));
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }

  const Error& error() const {
    assert(!has_value());
    return std::get<1>(data_);
  }

 private:
  std::variant<T, Error> data_;
};

// Expected<void> equivalent.
struct Ok {};
using Status = Expected<Ok>;
inline Status ok() { return Ok{}; }

inline Error make_error(ErrorCode code, std::string message) {
  return Error{code, std::move(message)};
}

}  // namespace bdflat
