// Link faults with the rig over three hosts and exact expectations, one tool: the gateway's host
// cut for 10 s within the solver's kept history (500 solutions: 20 s at 25 Hz) and beyond it
// (5 s at 100 Hz), with multicast discovery and with discovery servers; random loss of 5 % and
// 30 % on the gateway's link; the solver's link limited to 1 Mbit/s at 100 Hz. Each prints how
// long the first solution took to be logged after the heal (docs/RIG.md).
#include "fault_rig.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

// The sequences the gateway never logged, from the truth of what the solver published, are
// exactly the log store's gap table, the gateway's report and mwd-log's listing.
void expect_gaps_reported_exactly(const FaultResult& r) {
  std::set<std::uint64_t> missing;
  for (std::uint64_t s : r.truth) {
    if (r.logged.count(s) == 0) missing.insert(s);
  }
  const auto expected = ranges_of(missing);
  std::cout << "missing after the cut: " << missing.size() << " solutions, "
            << ranges_text(expected) << "\n";
  EXPECT_FALSE(missing.empty()) << "the cut lost nothing: it proves nothing";
  EXPECT_EQ(ranges_text(r.gap_table), ranges_text(expected));
  EXPECT_NE(r.gateway_err.find(" missing=" + std::to_string(missing.size()) +
                               " gap_ranges=tool-1:" + ranges_text(expected) + "\n"),
            std::string::npos)
      << r.gateway_err;
  std::string csv = "tool_id,first_missing,last_missing,missing,";
  EXPECT_EQ(r.mwd_log_gaps.rfind(csv, 0), 0u) << r.mwd_log_gaps;
  for (const auto& [first, last] : expected) {
    const std::string row = "\ntool-1," + std::to_string(first) + "," + std::to_string(last) + "," +
                            std::to_string(last - first + 1) + ",";
    EXPECT_NE(r.mwd_log_gaps.find(row), std::string::npos) << r.mwd_log_gaps;
  }
}

class HostsFaultTest : public FaultRigTest {};

TEST_F(HostsFaultTest, a_ten_second_cut_of_the_gateway_within_the_kept_history_loses_nothing) {
  // GIVEN the rig at 25 Hz: the solver keeps 500 solutions, 20 s
  FaultRun run;
  run.rate_hz = 25;
  run.samples = 600;
  run.logged_before = 50;
  // WHEN the gateway's host is cut off for 10 s and healed
  run.fault = cut("c", 10s);
  FaultResult r;
  run_faulted(run, r);
  // THEN every solution is logged once, and no gap is reported
  expect_everything(r);
}

TEST_F(HostsFaultTest, a_ten_second_cut_beyond_the_kept_history_is_reported_exactly) {
  // GIVEN the rig at 100 Hz: the solver keeps 500 solutions, 5 s
  FaultRun run;
  run.rate_hz = 100;
  run.samples = 2200;
  run.logged_before = 200;
  // WHEN the gateway's host is cut off for 10 s and healed
  run.fault = cut("c", 10s);
  FaultResult r;
  run_faulted(run, r);
  // THEN what was lost is reported, exactly, in the log store, by the gateway and by mwd-log
  expect_gaps_reported_exactly(r);
}

TEST_F(HostsFaultTest, a_ten_second_cut_with_discovery_servers_loses_nothing) {
  // GIVEN the rig at 25 Hz, discovery through two servers on a link without multicast
  FaultRun run;
  run.rate_hz = 25;
  run.samples = 600;
  run.logged_before = 50;
  run.discovery_servers = true;
  // WHEN the gateway's host is cut off for 10 s and healed
  run.fault = cut("c", 10s);
  FaultResult r;
  run_faulted(run, r);
  // THEN the gateway finds the solver again through the servers and logs everything once
  expect_everything(r);
}

TEST_F(HostsFaultTest, five_percent_random_loss_on_the_gateway_link_loses_nothing) {
  // GIVEN the rig at 50 Hz WHEN 5 % of the frames each way on the gateway's link vanish
  // THEN reliable delivery still logs every solution once
  FaultRun run;
  run.rate_hz = 50;
  run.samples = 400;
  run.logged_before = 25;
  run.fault = [this]() -> std::optional<std::chrono::steady_clock::time_point> {
    EXPECT_TRUE(hosts().loss("c", 5));
    return std::nullopt;  // it lasts to the end
  };
  FaultResult r;
  run_faulted(run, r);
  EXPECT_GT(hosts().dropped("c"), 0) << "no frame was dropped: the test proves nothing";
  expect_everything(r);
}

TEST_F(HostsFaultTest, thirty_percent_random_loss_on_the_gateway_link_loses_nothing) {
  FaultRun run;
  run.rate_hz = 50;
  run.samples = 400;
  run.logged_before = 25;
  run.fault = [this]() -> std::optional<std::chrono::steady_clock::time_point> {
    EXPECT_TRUE(hosts().loss("c", 30));
    return std::nullopt;
  };
  FaultResult r;
  run_faulted(run, r);
  EXPECT_GT(hosts().dropped("c"), 0) << "no frame was dropped: the test proves nothing";
  expect_everything(r);
}

TEST_F(HostsFaultTest, one_tool_at_100_hz_through_a_one_megabit_link_loses_nothing) {
  // GIVEN the solver's host on a 1 Mbit/s link, both ways, one tool at 100 Hz
  FaultRun run;
  run.rate_hz = 100;
  run.samples = 800;
  run.logged_before = 1;
  run.fault = [this]() -> std::optional<std::chrono::steady_clock::time_point> {
    EXPECT_TRUE(hosts().shape("b", "1mbit"));
    return std::nullopt;
  };
  FaultResult r;
  run_faulted(run, r);
  expect_everything(r);
}

}  // namespace
}  // namespace mwd::test
