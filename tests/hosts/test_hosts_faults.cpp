// Link faults with the rig over three hosts and exact expectations, one tool: the gateway's host
// cut for 10 s within the solver's kept history (500 solutions: 20 s at 25 Hz) and beyond it
// (5 s at 100 Hz), with multicast discovery and with discovery servers; random loss of 5 % and
// 30 % on the gateway's link, and a gateway started late behind 30 % loss; the solver's link
// limited to 1 Mbit/s at 100 Hz. Each prints how long the first solution took to be logged after
// the heal (docs/RIG.md).
#include "fault_rig.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

class HostsFaultTest : public FaultRigTest {};

TEST_F(HostsFaultTest, a_ten_second_cut_of_the_gateway_within_the_kept_history_loses_nothing) {
  // GIVEN the rig at 25 Hz: the solver keeps 500 solutions, 20 s
  // WHEN the gateway's host is cut off for 10 s and healed
  const FaultRun run{25, 600, 50, cut("c", 10s)};
  FaultResult r;
  run_faulted(run, r);
  // THEN every solution is logged once, and no gap is reported
  expect_everything(r);
}

TEST_F(HostsFaultTest, a_ten_second_cut_beyond_the_kept_history_is_reported_exactly) {
  // GIVEN the rig at 100 Hz: the solver keeps 500 solutions, 5 s
  // WHEN the gateway's host is cut off for 10 s and healed
  const FaultRun run{100, 2200, 200, cut("c", 10s)};
  FaultResult r;
  run_faulted(run, r);
  // THEN what was lost is reported, exactly, in the log store, by the gateway and by mwd-log
  expect_gaps_reported_exactly(r);
}

TEST_F(HostsFaultTest, a_ten_second_cut_with_discovery_servers_loses_nothing) {
  // GIVEN the rig at 25 Hz, discovery through two servers on a link without multicast
  // WHEN the gateway's host is cut off for 10 s and healed
  const FaultRun run{25, 600, 50, cut("c", 10s), true};
  FaultResult r;
  run_faulted(run, r);
  // THEN the gateway finds the solver again through the servers and logs everything once
  expect_everything(r);
}

TEST_F(HostsFaultTest, five_percent_random_loss_on_the_gateway_link_loses_nothing) {
  // GIVEN the rig at 50 Hz WHEN 5 % of the frames each way on the gateway's link vanish
  // THEN reliable delivery still logs every solution once
  const FaultRun run{50, 400, 25, lasting([this] { return hosts().loss("c", 5); })};
  FaultResult r;
  run_faulted(run, r);
  EXPECT_GT(hosts().dropped("c"), 0) << "no frame was dropped: the test proves nothing";
  expect_everything(r);
}

TEST_F(HostsFaultTest, thirty_percent_random_loss_on_the_gateway_link_loses_nothing) {
  const FaultRun run{50, 400, 25, lasting([this] { return hosts().loss("c", 30); })};
  FaultResult r;
  run_faulted(run, r);
  EXPECT_GT(hosts().dropped("c"), 0) << "no frame was dropped: the test proves nothing";
  expect_everything(r);
}

TEST_F(HostsFaultTest, a_gateway_started_late_behind_thirty_percent_loss_logs_the_kept_history) {
  // GIVEN the rig at 50 Hz without its gateway, 400 solutions published (within the 500 kept)
  // WHEN the gateway starts then, on a link that drops 30 % of the frames each way
  FaultRun run{50, 400, 0, lasting([this] { return hosts().loss("c", 30); })};
  run.late_gateway = true;
  FaultResult r;
  run_faulted(run, r);
  EXPECT_GT(hosts().dropped("c"), 0) << "no frame was dropped: the test proves nothing";
  // THEN its catch-up from the solver's kept history logs every solution once, no gap
  expect_everything(r);
}

TEST_F(HostsFaultTest, one_tool_at_100_hz_through_a_one_megabit_link_loses_nothing) {
  // GIVEN the solver's host on a 1 Mbit/s link, both ways, one tool at 100 Hz
  const FaultRun run{100, 800, 1, lasting([this] { return hosts().shape("b", "1mbit"); })};
  FaultResult r;
  run_faulted(run, r);
  expect_everything(r);
}

}  // namespace
}  // namespace mwd::test
