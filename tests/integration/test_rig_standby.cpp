// A hot-standby solver: two mwd-solver processes on a rig with exclusive ownership (docs/RIG.md).
// The primary is killed with SIGKILL at 100 Hz; the gateway's log store must hold every attitude
// once, the standby's attitudes must reach the readers, and a restarted primary must take over
// again. Which solver wrote an attitude is told by the writer id a reader sees (a test-side
// reader on the bus) and each solver's health detail (attitude_writer=..., its instance name).
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "mwd/transport/fastdds_bus.hpp"
#include "rig_fixture.hpp"
#include "rig_truth.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

// A participant of the rig in the test: which writer each attitude came from, and each solver's
// attitude writer by instance name (from the health topic).
class OwnerObserver {
 public:
  core::Status start(int domain_id) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = loopback_qos();
    config.participant_name = "standby-test-observer";
    config.exclusive_ownership = true;
    auto bus = transport::make_fastdds_bus(config);
    if (!bus.ok()) return bus.status();
    bus_ = std::move(bus).value();
    auto attitudes = bus_->subscribe<transport::AttitudeMsg>(
        [this](const transport::AttitudeMsg& a, const transport::ReceiveInfo& info) {
          const std::lock_guard<std::mutex> lock(mutex_);
          ++from_[transport::to_string(info.writer)];
          last_writer_ = transport::to_string(info.writer);
          (void)a;
        });
    if (!attitudes.ok()) return attitudes.status();
    attitudes_ = std::move(attitudes).value();
    auto health = bus_->subscribe<transport::ServiceHealthMsg>(
        [this](const transport::ServiceHealthMsg& h, const transport::ReceiveInfo&) {
          const auto at = h.detail.find("attitude_writer=");
          if (at == std::string::npos) return;
          std::istringstream rest(h.detail.substr(at + 16));
          std::string id;
          rest >> id;
          const std::lock_guard<std::mutex> lock(mutex_);
          writer_of_[h.service] = id;
        });
    if (!health.ok()) return health.status();
    health_ = std::move(health).value();
    return {};
  }

  // The attitude writer the solver of this instance name reports ("" before its health).
  std::string writer_of(const std::string& service) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = writer_of_.find(service);
    return it == writer_of_.end() ? std::string() : it->second;
  }
  std::uint64_t attitudes_from(const std::string& writer) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = from_.find(writer);
    return it == from_.end() ? 0 : it->second;
  }
  std::string last_writer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return last_writer_;
  }
  void forget_attitudes() {
    const std::lock_guard<std::mutex> lock(mutex_);
    from_.clear();
  }

 private:
  std::unique_ptr<transport::MessageBus> bus_;
  std::unique_ptr<transport::Subscription> attitudes_;
  std::unique_ptr<transport::Subscription> health_;
  std::mutex mutex_;
  std::map<std::string, std::uint64_t> from_;
  std::map<std::string, std::string> writer_of_;
  std::string last_writer_;
};

class RigStandbyTest : public RigTest {
 protected:
  static constexpr std::uint64_t kSamples = 1500;  // 15 s at 100 Hz

  // A solver config: its instance name (on the health topic) and its ownership strength.
  std::string solver_config(const std::string& name, int strength) {
    const std::string file = name + ".yaml";
    write_file(file,
               "bus:\n  ownership: exclusive\n  ownership_strength: " + std::to_string(strength) +
                   "\nsolver:\n  instance_name: " + name + "\n  health_interval_ms: 200\n");
    return path(file);
  }
  ChildProcess& start_solver(const std::string& label, const std::string& name, int strength) {
    return start(label, "mwd-solver",
                 {"--config", solver_config(name, strength), "--ref-field-nt", "50000",
                  "--ref-dip-deg", "60"});
  }

  // The rig at 100 Hz with the primary (strength 20) and the standby (10), both solving; the
  // gateway logs. Returns once the observer knows both writers and attitudes flow.
  void start_rig() {
    write_file("scenario.yaml", noise_free_scenario(kOneTool, 100.0));
    ASSERT_TRUE(line_.ok());
    ASSERT_TRUE(observer_.start(domain_id_).ok());
    gateway_ = &start("gateway", "mwd-gateway",
                      {"--ownership", "exclusive", "--device", line_.device(), "--tool-id",
                       "tool-1", "--log-store", path("log.sqlite")});
    primary_ = &start_solver("primary-0", "solver-primary", 20);
    standby_ = &start_solver("standby", "solver-standby", 10);
    ASSERT_TRUE(eventually(
        [&] {
          return !observer_.writer_of("solver-primary").empty() &&
                 !observer_.writer_of("solver-standby").empty();
        },
        20s, 100ms))
        << primary_->err() << standby_->err();
    std::this_thread::sleep_for(1s);  // discovery of the solvers' attitude writers
    acquisition_ = &start("acquisition", "mwd-acquisition",
                          {"--scenario", path("scenario.yaml"), "--count", std::to_string(kSamples),
                           "--wait-for-readers-s", "10"});
    ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= 200; }, 30s, 100ms))
        << gateway_->err();
  }

  // Every sequence 0..kSamples-1 in the log store exactly once.
  void expect_every_solution_logged_once() {
    ASSERT_EQ(acquisition_->wait_for_exit(60s), 0) << acquisition_->err();
    eventually([&] { return log_count("log.sqlite") >= kSamples; }, 20s, 200ms);
    EXPECT_EQ(gateway_->stop(), 0) << gateway_->err();
    auto store = open_log("log.sqlite");
    ASSERT_TRUE(store);
    auto rows = store->query({});
    ASSERT_TRUE(rows.ok());
    std::multiset<std::uint64_t> sequences;
    for (const auto& row : *rows) sequences.insert(row.attitude.sequence);
    std::vector<std::uint64_t> missing, twice;
    for (std::uint64_t s = 0; s < kSamples; ++s) {
      if (sequences.count(s) == 0) missing.push_back(s);
      if (sequences.count(s) > 1) twice.push_back(s);
    }
    std::ostringstream listed;
    for (std::size_t i = 0; i < missing.size() && i < 50; ++i) listed << " " << missing[i];
    EXPECT_EQ(sequences.size(), kSamples);
    EXPECT_TRUE(missing.empty()) << missing.size() << " missing:" << listed.str();
    EXPECT_TRUE(twice.empty()) << twice.size() << " twice";
  }

  LegacyLine line_;
  OwnerObserver observer_;
  ChildProcess* gateway_ = nullptr;
  ChildProcess* primary_ = nullptr;
  ChildProcess* standby_ = nullptr;
  ChildProcess* acquisition_ = nullptr;
};

TEST_F(RigStandbyTest, standby_takes_over_from_a_killed_primary_and_every_solution_is_logged_once) {
  // GIVEN the rig at 100 Hz, the primary owning tool-1's attitudes
  ASSERT_NO_FATAL_FAILURE(start_rig());
  const std::string primary = observer_.writer_of("solver-primary");
  const std::string standby = observer_.writer_of("solver-standby");
  ASSERT_NE(primary, standby);
  // (each solver writes at strength 0 for its first 2 s: either may own the first solutions)
  ASSERT_TRUE(eventually([&] { return observer_.attitudes_from(primary) >= 100; }, 20s, 50ms));
  observer_.forget_attitudes();
  ASSERT_TRUE(eventually([&] { return observer_.attitudes_from(primary) >= 100; }, 20s, 50ms));
  // The standby solves too, but its attitudes are not taken while the primary lives (a rare
  // lapse of the primary on a loaded machine may hand over a few).
  EXPECT_GT(observer_.attitudes_from(primary), 2 * observer_.attitudes_from(standby));
  // WHEN the primary is killed without warning
  primary_->send(SIGKILL);
  ASSERT_TRUE(primary_->wait_for_exit(5s).has_value());
  // THEN the standby's attitudes arrive, and the log store holds every solution once
  EXPECT_TRUE(eventually([&] { return observer_.attitudes_from(standby) >= 100; }, 20s, 50ms));
  EXPECT_EQ(observer_.last_writer(), standby);
  expect_every_solution_logged_once();
  EXPECT_EQ(standby_->stop(), 0) << standby_->err();
  // The gateway saw the change and read the standby's kept history.
  EXPECT_NE(gateway_->err().find("attitudes now from writer " + standby), std::string::npos)
      << gateway_->err();
}

TEST_F(RigStandbyTest, restarted_primary_takes_over_again_and_every_solution_is_logged_once) {
  // GIVEN the rig at 100 Hz, the primary killed and the standby owning tool-1's attitudes
  ASSERT_NO_FATAL_FAILURE(start_rig());
  const std::string standby = observer_.writer_of("solver-standby");
  primary_->send(SIGKILL);
  ASSERT_TRUE(primary_->wait_for_exit(5s).has_value());
  ASSERT_TRUE(eventually([&] { return observer_.attitudes_from(standby) >= 50; }, 20s, 50ms));
  // WHEN the primary starts again (a new writer, of the higher strength)
  const std::string old_primary = observer_.writer_of("solver-primary");
  primary_ = &start_solver("primary-1", "solver-primary", 20);
  ASSERT_TRUE(eventually(
      [&] {
        const std::string now = observer_.writer_of("solver-primary");
        return !now.empty() && now != old_primary;
      },
      20s, 100ms))
      << primary_->err();
  const std::string primary = observer_.writer_of("solver-primary");
  // THEN its attitudes arrive and the standby's no longer do
  ASSERT_TRUE(eventually([&] { return observer_.attitudes_from(primary) >= 100; }, 20s, 50ms))
      << primary_->err();
  observer_.forget_attitudes();
  ASSERT_TRUE(eventually([&] { return observer_.attitudes_from(primary) >= 50; }, 20s, 50ms));
  EXPECT_GT(observer_.attitudes_from(primary), 2 * observer_.attitudes_from(standby));
  // AND the log store holds every solution once
  expect_every_solution_logged_once();
  EXPECT_EQ(primary_->stop(), 0) << primary_->err();
  EXPECT_EQ(standby_->stop(), 0) << standby_->err();
}

}  // namespace
}  // namespace mwd::test
