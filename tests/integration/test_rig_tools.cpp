// Tools come and go through the real mwd-solver: thousands of tool ids one after another (the
// solver releases each after its idle timeout, its state and instances), and a writer
// flooding tool ids outside the solver's allow-list. The test publishes raw samples and reads
// attitudes and the solver's health through its own Fast DDS bus, as the gateway does.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "mwd/acquisition/simulator_source.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/test/flood_writer_profile.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

transport::RawSampleMsg sample_of(const std::string& tool, std::uint64_t sequence) {
  static const core::SimulatedSample kReading = [] {
    core::SensorSimulator sim({}, {});
    return sim.sample({30.0, 89.4, 132.1});
  }();
  transport::RawSampleMsg msg = acquisition::to_raw_sample(kReading, {}, messages::kUndefined);
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence) * 10'000'000;
  return msg;
}

// kB from /proc/PID/status.
long resident_kb(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

// A number of the solver's health detail ("key=N").
std::optional<std::uint64_t> detail_value(const std::string& detail, const std::string& key) {
  const std::regex pattern("(^| )" + key + "=([0-9]+)");
  std::smatch match;
  if (!std::regex_search(detail, match, pattern)) return std::nullopt;
  return std::stoull(match[2].str());
}

class RigToolsTest : public RigTest {
 protected:
  static void SetUpTestSuite() {
    // Once per process: Fast DDS refuses a profile name defined twice.
    auto* factory = eprosima::fastdds::dds::DomainParticipantFactory::get_instance();
    ASSERT_EQ(factory->load_XML_profiles_string(test::kFloodWriterProfiles,
                                                std::strlen(test::kFloodWriterProfiles)),
              eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
  }

  std::unique_ptr<transport::MessageBus> test_bus(const std::string& name,
                                                  transport::FastDdsBusConfig config = {}) {
    config.domain_id = domain_id_;
    config.qos_file = loopback_qos();
    config.participant_name = name;
    auto bus = transport::make_fastdds_bus(config);
    EXPECT_TRUE(bus.ok()) << bus.status().message();
    return bus.ok() ? std::move(bus).value() : nullptr;
  }

  // Attitudes per tool (sequences in arrival order, the writer of the last) and the latest
  // health detail of the solver of that instance name.
  void watch(transport::MessageBus& bus, const std::string& solver = "mwd-solver") {
    attitudes_ =
        std::move(bus.subscribe<transport::AttitudeMsg>([this](const transport::AttitudeMsg& m,
                                                               const transport::ReceiveInfo& info) {
          const std::lock_guard<std::mutex> lock(mutex_);
          sequences_[m.tool_id].push_back(m.sequence);
          last_writer_[m.tool_id] = transport::to_string(info.writer);
          arrived_.notify_all();
        })).value();
    health_ = std::move(bus.subscribe<transport::ServiceHealthMsg>(
                            [this, solver](const transport::ServiceHealthMsg& m,
                                           const transport::ReceiveInfo&) {
                              if (m.service != solver) return;
                              const std::lock_guard<std::mutex> lock(mutex_);
                              detail_ = m.detail;
                              ++health_reports_;
                              unknown_tools_ = m.unknown_tools;
                            }))
                  .value();
  }
  std::size_t received(const std::string& tool) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = sequences_.find(tool);
    return it == sequences_.end() ? 0 : it->second.size();
  }
  // Waits for `count` solutions of `tool`, calling `meanwhile` at least every 50 ms.
  template <typename Meanwhile>
  bool wait_solutions(const std::string& tool, std::size_t count, Meanwhile meanwhile,
                      std::chrono::seconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::unique_lock<std::mutex> lock(mutex_);
    while (sequences_[tool].size() < count) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      if (!arrived_.wait_for(lock, std::chrono::milliseconds(50),
                             [&] { return sequences_[tool].size() >= count; })) {
        lock.unlock();
        if (!meanwhile()) return false;
        lock.lock();
      }
    }
    return true;
  }
  std::vector<std::uint64_t> sequences(const std::string& tool) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return sequences_[tool];
  }
  std::optional<std::uint64_t> health(const std::string& key) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (key == "unknown_tools" && !detail_.empty()) return unknown_tools_;
    return detail_value(detail_, key);
  }
  // The solver's attitude writer now ("attitude_writer=ID" in its health detail).
  std::string attitude_writer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::regex pattern("(^| )attitude_writer=([^ ]+)");
    std::smatch match;
    return std::regex_search(detail_, match, pattern) ? match[2].str() : std::string();
  }
  std::string last_writer_of(const std::string& tool) {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto it = last_writer_.find(tool);
    return it == last_writer_.end() ? std::string() : it->second;
  }
  std::uint64_t health_reports() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return health_reports_;
  }
  std::size_t tools_seen() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return sequences_.size();
  }

  // Every sequence 1..n once: no solution missed, none twice. (Not in order across a renewal
  // of the solver's writer: the retired one may still repair a sample the fresh one follows.)
  static void expect_continuous(std::vector<std::uint64_t> got, std::uint64_t n,
                                const std::string& tool) {
    ASSERT_EQ(got.size(), n) << tool;
    std::sort(got.begin(), got.end());
    for (std::uint64_t i = 0; i < n; ++i) ASSERT_EQ(got[i], i + 1) << tool << " at " << i;
  }

  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::string, std::vector<std::uint64_t>> sequences_;
  std::map<std::string, std::string> last_writer_;
  std::string detail_;
  std::uint64_t unknown_tools_ = 0;
  std::uint64_t health_reports_ = 0;
  std::unique_ptr<transport::Subscription> attitudes_;
  std::unique_ptr<transport::Subscription> health_;
};

// Two tools that stay, written every 20 ms from a thread of their own whatever the test waits
// for, from sequence 1 under ids of their own.
class Stayers {
 public:
  explicit Stayers(transport::Writer<transport::RawSampleMsg>& writer)
      : thread_([this, &writer] {
          while (staying_) {
            const std::uint64_t next = written_ + 1;
            for (const std::string id : {"stayed-1", "stayed-2"}) {
              if (!writer.write(sample_of(id, next)).ok()) failed_ = true;
            }
            written_ = next;
            std::this_thread::sleep_for(20ms);
          }
        }) {}
  ~Stayers() { stop(); }
  Stayers(const Stayers&) = delete;
  Stayers& operator=(const Stayers&) = delete;

  void stop() {
    staying_ = false;
    if (thread_.joinable()) thread_.join();
  }
  std::uint64_t written() const { return written_; }
  bool failed() const { return failed_; }

 private:
  std::atomic<bool> staying_{true};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> failed_{false};
  std::thread thread_;  // last: it starts once the rest is in place
};

class RigToolsComeAndGoTest : public RigToolsTest {
 protected:
  static constexpr std::uint64_t kSamplesPerTool = 10;

  // The solver matched once a first solution of a probe tool arrives.
  void probe(transport::Writer<transport::RawSampleMsg>& writer, ChildProcess& solver) {
    std::uint64_t sequence = 0;
    ASSERT_TRUE(eventually(
        [&] { return writer.write(sample_of("probe", ++sequence)).ok() && received("probe") > 0; },
        20s, 50ms))
        << solver.err();
  }

  // `count` tool ids one after another ("come-N"), ten samples each then silent. They are
  // written by publishers that come and go too, a hundred tools each (an acquisition restarted
  // with new tools): a raw-sample writer has the profiles' instance limit and, like every Fast
  // DDS writer, frees instances only when renewed (docs/RIG.md); a publisher that goes lets the
  // solver's reader free its tools. `after_thousand(n)` is called once every 1000 tools (and
  // the probe) are released.
  void come_and_go(transport::MessageBus& bus, int count, ChildProcess& solver,
                   const std::function<void(int)>& after_thousand) {
    constexpr int kAhead = 20;
    constexpr int kToolsPerPublisher = 100;
    constexpr int kActive = 200;  // a fifth of the instance limit
    // The solver's release thread also renews its writers and publishes its health: a renewal
    // holds the health report back up to 15 s (three writers, each up to 2 s for the fresh one
    // to match, 1 s of hand-over and 2 s for the retired one's acknowledgement).
    constexpr auto kReleaseWait = std::chrono::seconds(60);
    const auto nothing = [] { return true; };
    std::unique_ptr<transport::Writer<transport::RawSampleMsg>> publisher;
    for (int n = 0; n < count && !HasFatalFailure(); ++n) {
      if (n % kToolsPerPublisher == 0) {
        if (publisher) {
          ASSERT_TRUE(publisher->wait_for_acknowledgments(10s)) << n;
        }
        publisher = std::move(bus.writer<transport::RawSampleMsg>()).value();
        // Volatile: what it writes before it matched the solver would be lost.
        ASSERT_TRUE(eventually([&] { return publisher->matched_readers() > 0; }, 20s, 5ms)) << n;
      }
      const std::string tool = "come-" + std::to_string(n);
      for (std::uint64_t s = 1; s <= kSamplesPerTool; ++s) {
        ASSERT_TRUE(publisher->write(sample_of(tool, s)).ok()) << tool;
      }
      // Paced by the solver: at most kAhead tools ahead of its solutions, so that a busy
      // solver is not flooded, and at most kActive not yet released. Tools that come faster
      // than they go idle are all active at once: more than the profiles' 1000 instances would
      // be refused (publish_errors), which is the limit, not a failure to release.
      if (n >= kAhead) {
        const std::string behind = "come-" + std::to_string(n - kAhead);
        ASSERT_TRUE(wait_solutions(behind, kSamplesPerTool, nothing)) << behind << solver.err();
      }
      if (n >= kActive) {
        // Released by then: the probe and the tools up to come-(n - kActive).
        const auto released = static_cast<std::uint64_t>(n - kActive) + 2;
        ASSERT_TRUE(eventually([&] { return health("tools_released").value_or(0) >= released; },
                               kReleaseWait, 20ms))
            << n << solver.err();
      }
      if (n % 1000 == 999) {
        const auto released = static_cast<std::uint64_t>(n) + 2;
        ASSERT_TRUE(eventually([&] { return health("tools_released").value_or(0) >= released; },
                               kReleaseWait))
            << solver.err();
        after_thousand(n + 1);
      }
    }
    ASSERT_TRUE(publisher->wait_for_acknowledgments(10s));
  }

  // After the tools: a new tool is still served, and the stayers' last solutions arrive.
  void serve_a_new_tool_and_stop(transport::Writer<transport::RawSampleMsg>& writer,
                                 Stayers& stayers, ChildProcess& solver) {
    const auto nothing = [] { return true; };
    for (std::uint64_t s = 1; s <= kSamplesPerTool; ++s) {
      ASSERT_TRUE(writer.write(sample_of("new-tool", s)).ok());
    }
    ASSERT_TRUE(wait_solutions("new-tool", kSamplesPerTool, nothing)) << solver.err();
    stayers.stop();
    ASSERT_FALSE(stayers.failed());
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    ASSERT_TRUE(wait_solutions("stayed-2", stayers.written(), nothing));
    ASSERT_TRUE(wait_solutions("stayed-1", stayers.written(), nothing));
  }

  // Solutions that came twice: of the tools that came (and the new one), of the two stayers.
  struct Twice {
    std::uint64_t coming = 0;
    std::uint64_t staying = 0;
  };
  // Every solution of the tools that came, of the stayers and of the new tool arrived; returns
  // how many came twice.
  Twice expect_every_solution(int count, std::uint64_t stayed) {
    const auto check = [&](const std::string& tool, std::uint64_t n) -> std::uint64_t {
      std::vector<std::uint64_t> got = sequences(tool);
      std::sort(got.begin(), got.end());
      const auto unique_end = std::unique(got.begin(), got.end());
      const auto twice = static_cast<std::uint64_t>(got.end() - unique_end);
      got.erase(unique_end, got.end());
      expect_continuous(got, n, tool);
      return twice;
    };
    Twice twice;
    for (int n = 0; n < count; ++n)
      twice.coming += check("come-" + std::to_string(n), kSamplesPerTool);
    twice.coming += check("new-tool", kSamplesPerTool);
    twice.staying = check("stayed-1", stayed) + check("stayed-2", stayed);
    return twice;
  }
};

// 5000 tool ids one after another beside two tools that stay: five times every profile's
// instance limit. The solver releases each (its idle timeout 1 s), serves a new tool at the
// end, never misses a solution of the two that stay, and its memory after 5000 tools is that
// after 2000 (a state or instance kept per tool would show).
TEST_F(RigToolsComeAndGoTest, five_thousand_tools_one_after_another_are_served_and_released) {
  constexpr int kTools = 5000;
  auto& solver =
      start("solver", "mwd-solver", {"--health-interval-ms", "200", "--tool-idle-timeout-s", "1"});
  // A durable reader (the recorder's), so it also gets what a renewed writer of the solver
  // wrote before the reader matched it (docs/RIG.md; the gateway catches up from the kept
  // history instead).
  transport::FastDdsBusConfig reader_config;
  reader_config.reader_profiles = {{transport::kAttitudeTopic, "mwd/attitude.recorder.reader"}};
  auto bus = test_bus("rig-tools", reader_config);
  ASSERT_TRUE(bus);
  watch(*bus);
  auto writer = std::move(bus->writer<transport::RawSampleMsg>()).value();
  probe(*writer, solver);
  Stayers stayers(*writer);

  std::vector<long> rss_kb;  // after each 1000 tools released
  come_and_go(*bus, kTools, solver, [&](int tools) {
    rss_kb.push_back(resident_kb(solver.pid()));
    std::printf("mwd-solver VmRSS after %d tools: %ld kB\n", tools, rss_kb.back());
  });
  if (HasFatalFailure()) return;
  EXPECT_EQ(health("tools_released"), static_cast<std::uint64_t>(kTools) + 1);
  serve_a_new_tool_and_stop(*writer, stayers, solver);
  if (HasFatalFailure()) return;
  const Twice twice = expect_every_solution(kTools, stayers.written());
  EXPECT_EQ(twice.coming, 0U);
  EXPECT_EQ(twice.staying, 0U);
  EXPECT_EQ(health("publish_errors"), 0U);
  EXPECT_EQ(solver.stop(), 0);
  // The tools that stayed were never released: their first sample is logged once.
  const std::string log = solver.err();
  for (const std::string tool : {"stayed-1", "stayed-2"}) {
    std::size_t count = 0;
    const std::string line = "tool '" + tool + "': first sample";
    for (auto at = log.find(line); at != std::string::npos; at = log.find(line, at + 1)) ++count;
    EXPECT_EQ(count, 1U) << tool;
  }

  // Memory: a tool's state, sequence track and instances are kilobytes (the ten solutions its
  // attitude writer keeps alone are ~4 kB); kept for the 3000 tools from 2000 to 5000 they
  // would add 12 MB, and even the 1.3 kB per tool that Fast DDS 2.9 kept of unregistered
  // instances (measured) 3.9 MB. The first 2000 are the warm-up of Fast DDS's pools (1 to 3 MB
  // measured); 3 MB is the margin for the allocator's slack.
  ASSERT_EQ(rss_kb.size(), static_cast<std::size_t>(kTools / 1000));
  ASSERT_GT(rss_kb[1], 0);
  EXPECT_LE(rss_kb.back(), rss_kb[1] + 3 * 1024);
}

// A primary and its hot standby (exclusive ownership) serve 1500 tools one after another,
// beside two that stay: each of their writers is renewed every 100 released tools, past the
// instance limit, and hands over to the fresh one without a solution lost; through all the
// renewals the primary stays the owner.
TEST_F(RigToolsComeAndGoTest,
       a_primary_and_its_standby_hand_over_their_writers_as_tools_come_and_go) {
  constexpr int kTools = 1500;
  const auto solver_config = [&](const std::string& name, int strength) {
    write_file(name + ".yaml",
               "bus:\n  ownership: exclusive\n  ownership_strength: " + std::to_string(strength) +
                   "\nsolver:\n  instance_name: " + name + "\n  health_interval_ms: 200\n");
    return path(name + ".yaml");
  };
  auto& primary =
      start("primary", "mwd-solver",
            {"--config", solver_config("solver-primary", 20), "--tool-idle-timeout-s", "1"});
  auto& standby =
      start("standby", "mwd-solver",
            {"--config", solver_config("solver-standby", 10), "--tool-idle-timeout-s", "1"});
  transport::FastDdsBusConfig reader_config;
  reader_config.exclusive_ownership = true;
  reader_config.reader_profiles = {{transport::kAttitudeTopic, "mwd/attitude.recorder.reader"}};
  auto bus = test_bus("rig-tools", reader_config);
  ASSERT_TRUE(bus);
  watch(*bus, "solver-primary");
  auto writer = std::move(bus->writer<transport::RawSampleMsg>()).value();
  probe(*writer, primary);
  // Both solvers' writers are known before the tools come (their warm-up is over).
  ASSERT_TRUE(eventually([&] { return health("tools_active").has_value(); }, 20s)) << primary.err();
  std::this_thread::sleep_for(1s);
  Stayers stayers(*writer);

  come_and_go(*bus, kTools, primary, [](int) {});
  if (HasFatalFailure()) return;
  serve_a_new_tool_and_stop(*writer, stayers, primary);
  if (HasFatalFailure()) return;
  // With two solvers, a reader may get a solution twice (docs/RIG.md; the log store keeps it
  // once): a new tool's first solutions from whichever solver answered first, until the
  // stronger one's arrive (exclusive ownership owns nothing before a first sample); and a
  // stayer's at a hand-over, at most two of each tool per hand-over.
  const std::uint64_t renewals = kTools / 100;
  const Twice twice = expect_every_solution(kTools, stayers.written());
  EXPECT_LE(twice.staying, 2 * (1 + 2 * renewals));
  std::printf(
      "solutions that came twice: %llu of tools that came, %llu of the two stayers in %llu "
      "hand-overs of each solver's writer\n",
      static_cast<unsigned long long>(twice.coming), static_cast<unsigned long long>(twice.staying),
      static_cast<unsigned long long>(renewals));
  // The primary owns the tools still: the stayers' last solutions are its current writer's.
  EXPECT_EQ(last_writer_of("stayed-1"), attitude_writer());
  EXPECT_EQ(health("publish_errors"), 0U);
  EXPECT_EQ(primary.stop(), 0);
  EXPECT_EQ(standby.stop(), 0);
  for (ChildProcess* solver : {&primary, &standby}) {
    const std::string log = solver->err();
    std::size_t renewed = 0;
    const std::string line = "mwd/attitude: writer renewed";
    for (auto at = log.find(line); at != std::string::npos; at = log.find(line, at + 1)) ++renewed;
    EXPECT_GE(renewed, renewals - 1) << log.substr(0, 2000);
  }
}

// A writer floods 5000 tool ids outside the solver's allow-list (three times any reader's
// instance limit, never unregistered) while the two allowed tools run: every solution of the
// allowed tools is published, every flooded sample is counted as a tool not served (exactly:
// the flooder is reliable and KEEP_ALL, and waits until the solver acknowledged each), no
// state is made for one (tools_active stays 2) and the solver's memory does not grow with them.
TEST_F(RigToolsTest, a_flood_of_tool_ids_outside_the_allow_list_is_counted_and_locks_no_tool_out) {
  constexpr int kFlooded = 5000;
  auto& solver = start("solver", "mwd-solver",
                       {"--tool", "real-1", "--tool", "real-2", "--tool", "late-tool",
                        "--health-interval-ms", "200"});
  auto bus = test_bus("rig-tools");
  transport::FastDdsBusConfig flood_config;
  flood_config.writer_profiles = {{transport::kRawSampleTopic, test::kFloodWriterProfileName}};
  auto flood_bus = test_bus("rig-tools-flood", flood_config);
  ASSERT_TRUE(bus && flood_bus);
  watch(*bus);
  auto writer = std::move(bus->writer<transport::RawSampleMsg>()).value();
  auto flood = std::move(flood_bus->writer<transport::RawSampleMsg>()).value();
  std::uint64_t matching = 0;
  ASSERT_TRUE(eventually(
      [&] {
        ++matching;
        return writer->write(sample_of("real-1", matching)).ok() && received("real-1") > 0 &&
               health("unknown_tools").has_value();
      },
      20s, 50ms))
      << solver.err();
  // The flooder has matched the solver once its first sample is counted.
  ASSERT_TRUE(eventually(
      [&] {
        return flood->write(sample_of("flood-probe", 1)).ok() &&
               health("unknown_tools").value_or(0) > 0;
      },
      20s, 100ms))
      << solver.err();
  ASSERT_TRUE(flood->wait_for_acknowledgments(10s));
  // Its health after the acknowledgement has counted every probe.
  const std::uint64_t after_ack = health_reports();
  ASSERT_TRUE(eventually([&] { return health_reports() >= after_ack + 2; }, 10s));
  const std::uint64_t probes = *health("unknown_tools");
  const long rss_before = resident_kb(solver.pid());

  // The allowed tools from 1 under ids of their own: real-2 runs through the flood; the flood
  // goes out in bursts, a sample of real-2 between bursts.
  std::uint64_t real = 0;
  for (int n = 0; n < kFlooded; ++n) {
    ASSERT_TRUE(flood->write(sample_of("flood-" + std::to_string(n), 1)).ok()) << n;
    if (n % 10 == 9) {
      ++real;
      ASSERT_TRUE(writer->write(sample_of("real-2", real)).ok());
    }
    if (n % 500 == 499) {
      ASSERT_TRUE(writer->wait_for_acknowledgments(10s)) << n;
    }
  }
  ASSERT_TRUE(flood->wait_for_acknowledgments(20s));
  // An allowed tool that starts after the flood is served: the flood took no instance of the
  // solver's reader.
  for (std::uint64_t s = 1; s <= 10; ++s)
    ASSERT_TRUE(writer->write(sample_of("late-tool", s)).ok());
  ASSERT_TRUE(writer->wait_for_acknowledgments(10s));
  ASSERT_TRUE(
      eventually([&] { return received("late-tool") == 10 && received("real-2") == real; }, 20s))
      << solver.err();
  const std::uint64_t expected = probes + static_cast<std::uint64_t>(kFlooded);
  ASSERT_TRUE(eventually([&] { return health("unknown_tools").value_or(0) >= expected; }, 20s))
      << solver.err();
  // A report made after that one has seen every sample before it.
  const std::uint64_t reports = health_reports();
  ASSERT_TRUE(eventually([&] { return health_reports() >= reports + 2; }, 10s));
  const long rss_after = resident_kb(solver.pid());

  EXPECT_EQ(health("unknown_tools"), expected);
  EXPECT_EQ(health("tools_active"), 3U);  // real-1, real-2, late-tool
  expect_continuous(sequences("real-2"), real, "real-2");
  expect_continuous(sequences("late-tool"), 10, "late-tool");
  EXPECT_EQ(tools_seen(), 3U);  // no attitude of a flooded id
  EXPECT_EQ(solver.stop(), 0);
  // The log names the first few flooded ids, not 5000.
  std::size_t named = 0;
  const std::string log = solver.err();
  for (auto at = log.find("dropped: not in the served tools"); at != std::string::npos;
       at = log.find("dropped: not in the served tools", at + 1)) {
    ++named;
  }
  EXPECT_LE(named, 10U);
  EXPECT_GT(named, 0U);
  // A state or a reader instance per flooded id would be a kilobyte or more: 5 MB for 5000.
  // 4 MB is the margin for Fast DDS's pools and the allocator's slack.
  std::printf("mwd-solver VmRSS: %ld kB before the flood, %ld kB after %d flooded ids\n",
              rss_before, rss_after, kFlooded);
  ASSERT_GT(rss_before, 0);
  EXPECT_LE(rss_after, rss_before + 4 * 1024);
}

}  // namespace
}  // namespace mwd::test
