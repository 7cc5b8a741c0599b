// ipm::Status: the outcome of a solve (not an error; docs/design.md §4, kind 3).
// Note: inside namespace bdflat::ipm, `Status` is this enum; the Expected-based
// bdflat::Status is always written fully qualified there.
#pragma once

#include <optional>
#include <string_view>

namespace bdflat::ipm {

enum class Status {
  kSolved,                // all full-accuracy stopping criteria met
  kAlmostSolved,          // reduced-accuracy criteria met when progress stopped
  kPrimalInfeasible,      // certificate: z, y with G'z + A'y = 0, h'z + b'y < 0, z in K*
  kDualInfeasible,        // certificate: x with Gx + s = 0, Ax = 0, Px = 0, q'x < 0, s in K
  kMaxIterations,         // settings.max_iter reached
  kMaxTime,               // settings.time_limit_s reached
  kNumericalError,        // KKT factorization failed after all regularization retries / NaN
  kInsufficientProgress,  // step length collapsed; best iterate returned
};

const char* to_string(Status s) noexcept;
// Inverse of to_string ("kSolved" or "solved", case-insensitive); nullopt if unknown.
std::optional<Status> parse_status(std::string_view text) noexcept;

}  // namespace bdflat::ipm
