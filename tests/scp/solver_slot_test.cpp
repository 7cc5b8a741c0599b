// detail::Loop::solver_in, the solver slots of the SCP loop: stopping rules change in place
// (the analysis is kept), but a request for the other KKT path gets a solver on that path. The
// fallback slot serves both directions of a switch: before this was checked, a fallback made
// once for the quasidefinite path answered a later request for the normal-equations path with
// the path that had just failed (issue 17, "a latent bug seen in reading").
#include <doctest/doctest.h>

#include <optional>

#include "scp/loop.h"

using namespace bdflat;

TEST_CASE("scp.solver_slot_follows_the_requested_kkt_path") {
  std::optional<ipm::Solver> slot;
  ipm::Settings a;
  a.kkt_method = ipm::KktMethod::kNormalCholmod;
  ipm::Solver& first = scp::detail::Loop::solver_in(slot, a);
  CHECK(first.settings().kkt_method == ipm::KktMethod::kNormalCholmod);

  ipm::Settings looser = a;  // same path, other stopping rules: taken in place
  looser.tol_gap_rel = 1e-3;
  looser.max_iter = 17;
  ipm::Solver& same = scp::detail::Loop::solver_in(slot, looser);
  CHECK(&same == &*slot);
  CHECK(same.settings().kkt_method == ipm::KktMethod::kNormalCholmod);
  CHECK(same.settings().max_iter == 17);
  CHECK(same.settings().tol_gap_rel == doctest::Approx(1e-3));

  ipm::Settings other = a;  // the other path: a solver on it
  other.kkt_method = ipm::KktMethod::kQuasidefiniteSupernodal;
  CHECK(scp::detail::Loop::solver_in(slot, other).settings().kkt_method ==
        ipm::KktMethod::kQuasidefiniteSupernodal);
  CHECK(scp::detail::Loop::solver_in(slot, a).settings().kkt_method ==
        ipm::KktMethod::kNormalCholmod);
}
