#pragma once
// The rig over three hosts (acquisition on a, solver on b, gateway on c, optionally discovery
// servers on s0 and s1) with one tool, for the link-fault tests: it runs until the acquisition has
// published every sample, applies a fault in between, and checks the log store against the
// truth of what the solver published (the simulator's truth file, every sequence of which the
// solver received and published when its own health says raw_missing=0 and unpublished=none).
#include <chrono>
#include <functional>
#include <iostream>
#include <set>
#include <thread>

#include "../integration/rig_truth.hpp"
#include "hosts_fixture.hpp"

namespace mwd::test {

using namespace std::chrono_literals;  // NOLINT(google-build-using-namespace): test header

// Sequences as ranges "a-b" (one alone: "a"), comma separated: how the health and the test
// print them.
inline std::string ranges_text(const std::vector<std::pair<std::uint64_t, std::uint64_t>>& ranges) {
  std::string out;
  for (const auto& [first, last] : ranges) {
    out += (out.empty() ? "" : ",") + std::to_string(first);
    if (last != first) out += "-" + std::to_string(last);
  }
  return out;
}

// The ranges a sorted set of sequences forms.
inline std::vector<std::pair<std::uint64_t, std::uint64_t>> ranges_of(
    const std::set<std::uint64_t>& sequences) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  for (std::uint64_t s : sequences) {
    if (!out.empty() && out.back().second + 1 == s) {
      out.back().second = s;
    } else {
      out.emplace_back(s, s);
    }
  }
  return out;
}

struct FaultRun {
  double rate_hz = 50;
  std::uint64_t samples = 500;
  // Applied once `logged_before` solutions are in the log store; returns when the fault is healed
  // (or, for a fault that lasts, at once). Its return value: the heal's steady time, or empty.
  std::uint64_t logged_before = 100;
  std::function<std::optional<std::chrono::steady_clock::time_point>()> fault;
  bool discovery_servers = false;
  // The gateway starts only once the acquisition has published every sample, with the fault
  // already applied (a late or restarted gateway): everything it logs comes from the solver's
  // kept history, none of it live. `logged_before` is then unused.
  bool late_gateway = false;
};

struct FaultResult {
  std::set<std::uint64_t> truth;   // every sequence published
  std::set<std::uint64_t> logged;  // every sequence in the log store (checked: once each)
  std::vector<std::pair<std::uint64_t, std::uint64_t>> gap_table;  // the store's gaps of tool-1
  std::string gateway_err, solver_err, mwd_log_gaps;
  double recovery_s = -1;  // heal to the first solution logged after it (polled every 20 ms)
};

class FaultRigTest : public HostsRigTest {
 protected:
  void run_faulted(const FaultRun& run, FaultResult& result) {
    std::vector<std::string> names{"a", "b", "c"};
    if (run.discovery_servers) {
      names.push_back("s0");
      names.push_back("s1");
    }
    ASSERT_TRUE(make_hosts(names, !run.discovery_servers));
    if (run.discovery_servers) {
      const std::string s0 = hosts().address("s0"), s1 = hosts().address("s1");
      const ProcessResult made =
          run_process({std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd-profile.sh", "server",
                       s0 + ":11811", s1 + ":11811"});
      ASSERT_EQ(made.exit_code, 0) << made.err;
      write_file("site.xml", made.out);
      qos_file_ = path("site.xml");
      auto& server0 = start_on("s0", "server0", discovery_server(0, s0));
      auto& server1 = start_on("s1", "server1", discovery_server(1, s1));
      ASSERT_TRUE(server0.wait_for_output("Server Addresses", 20s)) << server0.err();
      ASSERT_TRUE(server1.wait_for_output("Server Addresses", 20s)) << server1.err();
    }
    LegacyLine line;
    ASSERT_TRUE(line.ok());
    write_file("scenario.yaml", noise_free_scenario(kOneTool, run.rate_hz));
    const auto start_gateway = [&]() -> ChildProcess& {
      return start_service(
          "c", "gateway", "mwd-gateway",
          {"--device", line.device(), "--tool-id", "tool-1", "--log-store", path("log.sqlite")});
    };
    ChildProcess* gateway = nullptr;
    if (!run.late_gateway) gateway = &start_gateway();
    auto& solver = start_service("b", "solver", "mwd-solver",
                                 {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
    auto& acquisition =
        start_service("a", "acquisition", "mwd-acquisition",
                      {"--scenario", path("scenario.yaml"), "--count", std::to_string(run.samples),
                       "--truth-csv", path("truth.csv"), "--wait-for-readers-s", "30"});
    if (!run.late_gateway) {
      ASSERT_TRUE(
          eventually([&] { return log_count("log.sqlite") >= run.logged_before; }, 60s, 20ms))
          << acquisition.err() << solver.err() << gateway->err();
      const auto logged_at_fault = log_count("log.sqlite");
      const auto healed = run.fault();
      if (healed) {
        const auto logged_at_heal = log_count("log.sqlite");
        ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") > logged_at_heal; }, 90s, 20ms))
            << "nothing logged after the heal\n"
            << gateway->err();
        result.recovery_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - *healed).count();
        std::cout << "fault: " << logged_at_fault << " logged at the fault, " << logged_at_heal
                  << " at the heal; first solution logged " << result.recovery_s
                  << " s after the heal\n";
        RecordProperty("recovery_s", std::to_string(result.recovery_s));
      }
    }
    ASSERT_EQ(acquisition.wait_for_exit(std::chrono::seconds(60 + run.samples / 10)), 0)
        << acquisition.err();
    if (run.late_gateway) {
      EXPECT_FALSE(run.fault()) << "a late gateway's fault lasts";
      gateway = &start_gateway();
    }
    const auto truth = read_truth(path("truth.csv"));
    ASSERT_EQ(truth.count("tool-1"), 1u);
    for (const auto& [sequence, t] : truth.at("tool-1")) result.truth.insert(sequence);
    ASSERT_EQ(result.truth.size(), run.samples);
    // The last solution the solver published is logged (a gap can only be seen before a later
    // one): then the gateway has all it will get.
    const std::uint64_t last = *result.truth.rbegin();
    const auto last_logged = [&] {
      auto store = open_log("log.sqlite");
      bool found = false;
      if (store) {
        (void)store->for_each({}, [&](const log_store::StoredAttitude& row) {
          found = row.attitude.sequence == last;
          return !found;
        });
      }
      return found;
    };
    const auto t_wait = std::chrono::steady_clock::now();
    EXPECT_TRUE(eventually(last_logged, 60s, 200ms))
        << "log holds " << log_count("log.sqlite") << " of " << run.samples << "\n"
        << gateway->err() << solver.err();
    std::cout << "after the acquisition's end, the last solution logged in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wait).count()
              << " s\n";
    EXPECT_EQ(solver.stop(), 0) << solver.err();
    EXPECT_EQ(gateway->stop(), 0) << gateway->err();
    result.gateway_err = gateway->err();
    result.solver_err = solver.err();

    auto store = open_log("log.sqlite");
    ASSERT_TRUE(store);
    auto rows = store->query({});
    ASSERT_TRUE(rows.ok()) << rows.status().message();
    for (const auto& row : *rows) {
      const auto& a = row.attitude;
      EXPECT_TRUE(result.logged.insert(a.sequence).second) << "sequence " << a.sequence << " twice";
      ASSERT_EQ(truth.at("tool-1").count(a.sequence), 1u) << a.sequence;
      const Truth& t = truth.at("tool-1").at(a.sequence);
      EXPECT_NEAR(a.inclination_deg, t.inclination_deg, 2e-6) << a.sequence;
      EXPECT_LT(angle_error_deg(a.azimuth_magnetic_deg, t.azimuth_deg), 2e-6) << a.sequence;
    }
    auto gaps = store->sequence_gaps("tool-1");
    ASSERT_TRUE(gaps.ok()) << gaps.status().message();
    for (const auto& g : *gaps) result.gap_table.emplace_back(g.gap.first, g.gap.last);
    const ProcessResult listed = run_process({bin("mwd-log"), path("log.sqlite"), "--gaps"});
    EXPECT_EQ(listed.exit_code, 0) << listed.err;
    result.mwd_log_gaps = listed.out;
    // The solver received and published every sample: a gap at the gateway is the link's.
    EXPECT_NE(result.solver_err.find("at stop: raw_missing=0 raw_gaps=none unpublished=none"),
              std::string::npos)
        << result.solver_err;
    for (const auto& frame : line.frames()) {
      EXPECT_TRUE(frame_matches_truth(frame, truth.at("tool-1")))
          << "frame " << frame.inclination_deg << " matches no true attitude";
    }
    // No host received a datagram split in pieces: on a lossy link one lost piece loses them all.
    for (const std::string& host : names) {
      EXPECT_EQ(hosts().fragments(host), 0) << "IP fragments received on host " << host;
    }
  }

  // Cuts `host`'s cable for `length` (the fault's length, not a synchronisation), then heals it.
  std::function<std::optional<std::chrono::steady_clock::time_point>()> cut(
      const std::string& host, std::chrono::seconds length) {
    return [this, host, length]() -> std::optional<std::chrono::steady_clock::time_point> {
      EXPECT_TRUE(hosts().set_link(host, false));
      std::this_thread::sleep_for(length);
      EXPECT_TRUE(hosts().set_link(host, true));
      return std::chrono::steady_clock::now();
    };
  }

  // A fault that lasts to the end of the run (loss, a rate limit): applied, checked, not healed.
  static std::function<std::optional<std::chrono::steady_clock::time_point>()> lasting(
      std::function<bool()> apply) {
    return [apply]() -> std::optional<std::chrono::steady_clock::time_point> {
      EXPECT_TRUE(apply());
      return std::nullopt;
    };
  }

  // Checks a run whose link lost nothing for good: every sequence logged once, no gap anywhere.
  static void expect_everything(const FaultResult& r) {
    EXPECT_EQ(r.logged, r.truth);
    EXPECT_TRUE(r.gap_table.empty()) << ranges_text(r.gap_table);
    EXPECT_NE(r.gateway_err.find("gaps=0 missing=0 gap_ranges=none"), std::string::npos)
        << r.gateway_err;
  }

  // Checks a run that lost some for good: the sequences the gateway never logged, from the truth
  // of what the solver published, are exactly the log store's gap table, the gateway's report
  // and mwd-log's listing.
  static void expect_gaps_reported_exactly(const FaultResult& r) {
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
    EXPECT_EQ(r.mwd_log_gaps.rfind("tool_id,first_missing,last_missing,missing,", 0), 0u)
        << r.mwd_log_gaps;
    for (const auto& [first, last] : expected) {
      const std::string row = "\ntool-1," + std::to_string(first) + "," + std::to_string(last) +
                              "," + std::to_string(last - first + 1) + ",";
      EXPECT_NE(r.mwd_log_gaps.find(row), std::string::npos) << r.mwd_log_gaps;
    }
  }
};

}  // namespace mwd::test
