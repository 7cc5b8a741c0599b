// IterationRecord::status_text (scp.h): the record's outcome in words for the log and report.
#include <string>

#include "scp/scp.h"

namespace bdflat::scp {

std::string IterationRecord::status_text() const {
  std::string t;
  if (kind == Finisher::kCetmFallback) {
    t = "cetm_fallback:";
    for (const std::string& n : notes) t += " " + n;
    return t;
  }
  if (kind == Finisher::kCetm) {
    if (!cetm_error.empty()) return "error: " + cetm_error;
    t = cetm::to_string(cetm_status);
  } else if (kind == Finisher::kLeastChange) {
    if (!cetm_error.empty()) return "error: " + cetm_error;
    t = flatten::to_string(flatten_status);
  } else {
    t = ipm::to_string(ipm_status);
  }
  for (const std::string& n : notes) t += " (" + n + ")";
  return t;
}

}  // namespace bdflat::scp
