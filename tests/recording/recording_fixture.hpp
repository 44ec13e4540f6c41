#pragma once
// The rig fixture (tests/integration/rig_fixture.hpp) plus what recording tests need: a second
// private domain for replays, a recording of a real acquisition run, the messages of an MCAP
// file, and an in-test subscriber that sees what a replay publishes.

#include <cstring>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "../integration/rig_fixture.hpp"
#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::test {

using namespace std::chrono_literals;

// Noise on: every sample differs, so a reordered or repeated sample would show.
inline std::string recording_scenario(double rate_hz, double first_hold_s = 1.0) {
  std::ostringstream out;
  out << "rate_hz: " << rate_hz << R"(
seed: 11
earth: {total_field_nT: 50000, dip_deg: 60, declination_deg: 0}
errors:
  inclinometer: {quantize: true, noise_deg: 0.02}
  magnetometer: {gain: 1, quantize: true, noise_nT: 40}
tools:
  - id: tool-1
    at_end: loop
    program:
      - {inclination_deg: 30, azimuth_deg: 89.4, toolface_deg: 132.1, hold_s: )"
      << first_hold_s << R"(}
      - {inclination_deg: 45, azimuth_deg: 200, toolface_deg: 10, ramp_s: 1, hold_s: 1}
      - {inclination_deg: 1.0, azimuth_deg: 300, toolface_deg: 50, ramp_s: 1, hold_s: 1}
)";
  return out.str();
}

struct FileMessage {
  std::string topic;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> data;
};

// Every readable message of a file, in log-time order (empty when it is not MCAP).
inline std::vector<FileMessage> file_messages(const std::string& path,
                                              const std::set<std::string>& topics = {}) {
  std::vector<FileMessage> out;
  auto reader = mcap::Reader::open(path);
  if (!reader.ok()) return out;
  mcap::ReadOptions options;
  options.topics = topics;
  (void)reader.value().read_messages(
      options, [&](const mcap::MessageView& m, const mcap::Channel& c, const mcap::Schema*) {
        out.push_back({c.topic, m.sequence, m.log_time_ns, m.publish_time_ns,
                       std::vector<std::uint8_t>(m.data, m.data + m.size)});
        return true;
      });
  return out;
}

inline std::size_t count_topic(const std::vector<FileMessage>& messages, const std::string& topic) {
  std::size_t n = 0;
  for (const auto& m : messages) n += m.topic == topic ? 1 : 0;
  return n;
}

// Raw samples as a rig reader in this process sees them, in arrival order.
class RawSampleProbe {
 public:
  bool start(int domain_id) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = loopback_qos();
    config.participant_name = "recording-test-probe";
    auto bus = transport::make_fastdds_bus(config);
    if (!bus.ok()) return false;
    bus_ = std::move(bus).value();
    auto subscription = bus_->subscribe<transport::RawSampleMsg>(
        [this](const transport::RawSampleMsg& msg, const transport::ReceiveInfo&) {
          const std::lock_guard<std::mutex> lock(mutex_);
          sequences_.push_back(msg.sequence);
        });
    if (!subscription.ok()) return false;
    subscription_ = std::move(subscription).value();
    return true;
  }
  std::vector<std::uint64_t> sequences() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return sequences_;
  }

 private:
  std::unique_ptr<transport::MessageBus> bus_;
  std::unique_ptr<transport::Subscription> subscription_;
  std::mutex mutex_;
  std::vector<std::uint64_t> sequences_;
};

class RecordingTest : public RigTest {
 protected:
  void SetUp() override {
    RigTest::SetUp();
    // The replay side's own domain: 214..229, apart from the rig's 100..199 and from the
    // built-in profile's bus test on 213.
    replay_lock_.emplace(214, 229);
    ASSERT_GE(replay_lock_->id(), 0) << replay_lock_->error();
    replay_domain_ = replay_lock_->id();
  }

  std::vector<std::string> bus_on(int domain) const {
    return {"--domain-id", std::to_string(domain), "--qos-file", loopback_qos()};
  }
  ChildProcess& start_on(int domain, const std::string& label, const std::string& exe,
                         std::vector<std::string> args) {
    std::vector<std::string> all = bus_on(domain);
    for (auto& a : args) all.push_back(std::move(a));
    return start(label, exe, std::move(all), false);
  }

  // Runs `mwd-<exe> args` to its end; its exit status (nothing on a timeout).
  std::optional<int> run(const std::string& label, const std::string& exe,
                         std::vector<std::string> args, std::chrono::milliseconds timeout = 60s) {
    return start(label, exe, std::move(args), false).wait_for_exit(timeout);
  }

  // Records `count` samples of the acquisition (rate_hz) on the rig's domain into `file`.
  void record_acquisition(const std::string& file, int count, double rate_hz,
                          std::vector<std::string> record_args = {}) {
    write_file("scenario.yaml", recording_scenario(rate_hz));
    std::vector<std::string> args{"--output", path(file), "--topic", "mwd/raw_sample"};
    for (auto& a : record_args) args.push_back(std::move(a));
    auto& recorder = start("record", "mwd-record", args);
    std::this_thread::sleep_for(1500ms);  // discovery: the first sample finds the recorder
    auto& acquisition = start("acquisition", "mwd-acquisition",
                              {"--scenario", path("scenario.yaml"), "--count",
                               std::to_string(count), "--wait-for-readers-s", "10"});
    ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
    std::this_thread::sleep_for(500ms);
    ASSERT_EQ(recorder.stop(), 0) << recorder.err();
    ASSERT_EQ(count_topic(file_messages(path(file)), "mwd/raw_sample"),
              static_cast<std::size_t>(count))
        << recorder.err();
  }

  std::optional<TestDomain> replay_lock_;
  int replay_domain_ = 0;
};

}  // namespace mwd::test
