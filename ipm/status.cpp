// ipm::Status names and parsing.
#include "ipm/status.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>

namespace bdflat::ipm {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kSolved:
      return "solved";
    case Status::kAlmostSolved:
      return "almost_solved";
    case Status::kPrimalInfeasible:
      return "primal_infeasible";
    case Status::kDualInfeasible:
      return "dual_infeasible";
    case Status::kMaxIterations:
      return "max_iterations";
    case Status::kMaxTime:
      return "max_time";
    case Status::kNumericalError:
      return "numerical_error";
    case Status::kInsufficientProgress:
      return "insufficient_progress";
  }
  return "unknown";
}

std::optional<Status> parse_status(std::string_view text) noexcept {
  std::string t;
  for (char c : text) {
    if (c != '_') t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  if (t.size() > 1 && t[0] == 'k') t.erase(0, 1);
  constexpr std::array kAll = {Status::kSolved,           Status::kAlmostSolved,
                               Status::kPrimalInfeasible, Status::kDualInfeasible,
                               Status::kMaxIterations,    Status::kMaxTime,
                               Status::kNumericalError,   Status::kInsufficientProgress};
  for (Status s : kAll) {
    std::string name;
    for (const char* p = to_string(s); *p != 0; ++p) {
      if (*p != '_') name.push_back(*p);
    }
    if (name == t) return s;
  }
  return std::nullopt;
}

}  // namespace bdflat::ipm
