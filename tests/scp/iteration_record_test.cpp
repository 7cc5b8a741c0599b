// IterationRecord::status_text: the words of the log and of the report's ipm_status, composed
// from the record's statuses and notes.
#include <doctest/doctest.h>

#include "scp/scp.h"

using namespace bdflat;

TEST_CASE("scp.iteration_record_status_text") {
  scp::IterationRecord r;  // an SCP step
  r.ipm_status = ipm::Status::kMaxIterations;
  CHECK(r.status_text() == "max_iterations");
  r.notes = {"fallback KKT ldl", "stalled: 3 steps"};
  CHECK(r.status_text() == "max_iterations (fallback KKT ldl) (stalled: 3 steps)");

  scp::IterationRecord c;  // a CETM attempt: Newton's status, not the IPM's
  c.kind = scp::Finisher::kCetm;
  c.ipm_status = ipm::Status::kNumericalError;
  c.cetm_status = cetm::Status::kConverged;
  c.notes = {"energy grows 3.2x: rejected, kept as fallback"};
  CHECK(c.is_cetm());
  CHECK(c.status_text() == std::string(cetm::to_string(cetm::Status::kConverged)) +
                               " (energy grows 3.2x: rejected, kept as fallback)");
  c.cetm_error = "CHOLMOD failed";
  CHECK(c.status_text() == "error: CHOLMOD failed");

  scp::IterationRecord f;
  f.kind = scp::Finisher::kCetmFallback;
  f.notes = {"CETM fallback of iteration 7 (...)"};
  CHECK(f.is_cetm());
  CHECK(f.status_text() == "cetm_fallback: CETM fallback of iteration 7 (...)");
  CHECK_FALSE(r.is_cetm());
}
