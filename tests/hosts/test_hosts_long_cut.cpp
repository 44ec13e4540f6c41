// A 60 s cut of the gateway's host at 100 Hz (twelve times the solver's kept history): discovery
// finds the solver again on its own, and what the cut lost is reported exactly, in the log store,
// by the gateway and by mwd-log. About 90 s: an executable of its own, for its timeout.
#include "fault_rig.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class HostsLongCutTest : public FaultRigTest {};

TEST_F(HostsLongCutTest, a_sixty_second_cut_of_the_gateway_is_reported_exactly) {
  FaultRun run;
  run.rate_hz = 100;
  run.samples = 7500;
  run.logged_before = 200;
  run.fault = cut("c", 60s);
  FaultResult r;
  run_faulted(run, r);
  std::set<std::uint64_t> missing;
  for (std::uint64_t s : r.truth) {
    if (r.logged.count(s) == 0) missing.insert(s);
  }
  const auto expected = ranges_of(missing);
  std::cout << "missing after the cut: " << missing.size() << " solutions, "
            << ranges_text(expected) << "\n";
  // How many depends on the acquisition's pace on a loaded machine; that some are is certain.
  EXPECT_FALSE(missing.empty()) << "the cut lost nothing: it proves nothing";
  EXPECT_EQ(ranges_text(r.gap_table), ranges_text(expected));
  EXPECT_NE(r.gateway_err.find(" missing=" + std::to_string(missing.size()) +
                               " gap_ranges=tool-1:" + ranges_text(expected) + "\n"),
            std::string::npos)
      << r.gateway_err;
  for (const auto& [first, last] : expected) {
    EXPECT_NE(r.mwd_log_gaps.find("\ntool-1," + std::to_string(first) + "," + std::to_string(last) +
                                  "," + std::to_string(last - first + 1) + ","),
              std::string::npos)
        << r.mwd_log_gaps;
  }
}

}  // namespace
}  // namespace mwd::test
