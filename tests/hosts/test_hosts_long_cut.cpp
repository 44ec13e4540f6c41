// A 60 s cut of the gateway's host at 100 Hz (twelve times the solver's kept history): discovery
// finds the solver again on its own, and what the cut lost is reported exactly, in the log store,
// by the gateway and by mwd-log. About 90 s: an executable of its own, for its timeout.
#include "fault_rig.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class HostsLongCutTest : public FaultRigTest {};

TEST_F(HostsLongCutTest, a_sixty_second_cut_of_the_gateway_is_reported_exactly) {
  const FaultRun run{100, 7500, 200, cut("c", 60s)};
  FaultResult r;
  run_faulted(run, r);
  expect_gaps_reported_exactly(r);
}

}  // namespace
}  // namespace mwd::test
