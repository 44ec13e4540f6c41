// The service over the in-process bus: simulated tools publish gap-free sequences whose
// values are core::SensorSimulator's at the scenario's true attitude; pacing is measured on a
// fake clock (no real time involved).
#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "mwd/acquisition/acquisition_service.hpp"
#include "mwd/acquisition/simulator_source.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace mwd::acquisition {
namespace {

// Time moves only when the service sleeps, or when a test source says work took time.
class FakeClock final : public PacingClock {
 public:
  std::int64_t now = 1'000'000'000;
  std::vector<std::int64_t> sleeps;
  std::int64_t now_ns() override { return now; }
  void sleep_until_ns(std::int64_t deadline_ns) override {
    sleeps.push_back(deadline_ns);
    if (deadline_ns > now) now = deadline_ns;
  }
  std::int64_t wall_ns() override { return now + 5'000'000'000'000; }
};

// Records what the bus carried.
struct Recorder {
  std::mutex mutex;
  std::vector<transport::RawSampleMsg> samples;
  std::vector<transport::ServiceHealthMsg> health;
  std::vector<std::unique_ptr<transport::Subscription>> subscriptions;

  void attach(transport::MessageBus& bus) {
    auto raw = bus.subscribe<transport::RawSampleMsg>(
        [this](const transport::RawSampleMsg& m, const transport::ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(mutex);
          samples.push_back(m);
        });
    auto h = bus.subscribe<transport::ServiceHealthMsg>(
        [this](const transport::ServiceHealthMsg& m, const transport::ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(mutex);
          health.push_back(m);
        });
    ASSERT_TRUE(raw.ok() && h.ok());
    subscriptions.push_back(std::move(raw).value());
    subscriptions.push_back(std::move(h).value());
  }
  std::map<std::string, std::vector<transport::RawSampleMsg>> by_tool() {
    std::map<std::string, std::vector<transport::RawSampleMsg>> out;
    for (const auto& s : samples) out[s.tool_id].push_back(s);
    return out;
  }
};

std::shared_ptr<const scenario::Scenario> three_tools() {
  auto s = scenario::load_scenario_file(std::string(MWD_SCENARIO_DIR) + "/three_tools.yaml");
  EXPECT_TRUE(s.ok()) << s.status().message();
  return std::make_shared<const scenario::Scenario>(std::move(s).value());
}

class AcquisitionServiceTest : public ::testing::Test {
 protected:
  transport::InProcessBus bus;
  Recorder recorder;
  FakeClock clock;
  void SetUp() override { recorder.attach(bus); }
};

TEST_F(AcquisitionServiceTest, simulated_tools_publish_gap_free_sequences_equal_to_the_simulator) {
  // GIVEN the three-tool scenario, 40 samples per tool
  const auto scenario = three_tools();
  constexpr std::int64_t kStart = 123'000'000'000;
  auto sources = make_simulator_sources(scenario, {}, kStart);
  ASSERT_TRUE(sources.ok()) << sources.status().message();
  AcquisitionConfig config;
  config.rate_hz = scenario->rate_hz;
  config.max_samples = 40;
  AcquisitionService service(config, bus, std::move(sources).value(), clock, nullptr);
  // WHEN it runs to the end
  ASSERT_TRUE(service.run({}).ok());
  // THEN each expected tool has sequences 0..39 in order
  auto by_tool = recorder.by_tool();
  ASSERT_EQ(by_tool.size(), 3u);
  for (const std::string id : {"tool-1", "tool-2", "tool-3"}) {
    const auto& samples = by_tool[id];
    ASSERT_EQ(samples.size(), 40u) << id;
    // AND every value equals a fresh SensorSimulator fed the true attitudes in order
    core::SensorSimulator reference(scenario->earth, scenario::errors_for_tool(*scenario, id));
    for (std::uint64_t seq = 0; seq < samples.size(); ++seq) {
      const auto& msg = samples[seq];
      EXPECT_EQ(msg.sequence, seq);
      EXPECT_EQ(msg.t_sample_ns, kStart + static_cast<std::int64_t>(seq) * 200'000'000);
      const auto truth = scenario::true_attitude_at(*scenario, id, seq);
      ASSERT_TRUE(truth.has_value());
      const core::SimulatedSample expected = reference.sample(*truth);
      EXPECT_EQ(msg.alpha_x_deg, expected.inclinometer.alpha_x_deg) << id << " #" << seq;
      EXPECT_EQ(msg.alpha_y_deg, expected.inclinometer.alpha_y_deg);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(msg.mag_counts[static_cast<std::size_t>(axis)], expected.mag_counts[axis]);
      }
      EXPECT_EQ(msg.mag_counts_per_gauss, 1300.0);
      EXPECT_EQ(msg.gravity_sensor, transport::GravitySensor::kInclinometer);
      EXPECT_EQ(msg.temperature_c, 75.0);
    }
  }
  EXPECT_EQ(service.counters().published, 120u);
  EXPECT_EQ(service.counters().skipped_ticks, 0u);
}

TEST_F(AcquisitionServiceTest, selected_tools_only_and_unknown_tool_is_an_error) {
  const auto scenario = three_tools();
  auto sources = make_simulator_sources(scenario, {"tool-2"}, 0);
  ASSERT_TRUE(sources.ok());
  ASSERT_EQ(sources.value().size(), 1u);
  EXPECT_EQ(sources.value()[0]->tool_id(), "tool-2");
  auto bad = make_simulator_sources(scenario, {"tool-9"}, 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("tool-9"), std::string::npos);
}

TEST_F(AcquisitionServiceTest, ticks_fall_on_absolute_deadlines_without_drift) {
  // GIVEN 10 Hz and a fake clock that moves only when the service sleeps
  const auto scenario = three_tools();
  auto sources = make_simulator_sources(scenario, {"tool-1"}, 0);
  ASSERT_TRUE(sources.ok());
  AcquisitionConfig config;
  config.rate_hz = 10.0;
  config.max_samples = 25;
  const std::int64_t start = clock.now;
  AcquisitionService service(config, bus, std::move(sources).value(), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());
  // THEN the service slept to exactly start + k * 100 ms, k = 1..24
  ASSERT_EQ(clock.sleeps.size(), 24u);
  for (std::size_t k = 1; k <= 24; ++k) {
    EXPECT_EQ(clock.sleeps[k - 1], start + static_cast<std::int64_t>(k) * 100'000'000);
  }
}

// A source that reports the clock at each read and can pretend a read took long or failed.
class ScriptedSource final : public SampleSource {
 public:
  ScriptedSource(FakeClock& clock, std::string id) : clock_(clock), id_(std::move(id)) {}
  const std::string& tool_id() const override { return id_; }
  core::Result<std::optional<transport::RawSampleMsg>> read(std::uint64_t sequence,
                                                            std::int64_t) override {
    read_times.push_back(clock_.now);
    asked.push_back(sequence);
    const auto call = asked.size() - 1;
    if (delay_at_call.count(call)) clock_.now += delay_at_call[call];
    if (fail_at_call.count(call)) return core::Status{core::StatusCode::kIoError, "bus down"};
    if (end_at_sequence && sequence >= *end_at_sequence) {
      return std::optional<transport::RawSampleMsg>{};
    }
    transport::RawSampleMsg msg;
    msg.tool_id = "ignored";  // the service sets tool id and sequence itself
    msg.sequence = 999;
    msg.magnetometer_status = flag_all ? core::kMagnetometerOverflow : 0u;
    return std::optional<transport::RawSampleMsg>{msg};
  }

  std::vector<std::int64_t> read_times;
  std::vector<std::uint64_t> asked;
  std::map<std::size_t, std::int64_t> delay_at_call;
  std::map<std::size_t, bool> fail_at_call;
  std::optional<std::uint64_t> end_at_sequence;
  bool flag_all = false;

 private:
  FakeClock& clock_;
  std::string id_;
};

TEST_F(AcquisitionServiceTest, falling_behind_skips_ticks_instead_of_bursting) {
  // GIVEN 10 Hz and a read at tick 3 that takes 250 ms
  auto source = std::make_unique<ScriptedSource>(clock, "slow");
  ScriptedSource& script = *source;
  script.delay_at_call[3] = 250'000'000;
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::move(source));
  AcquisitionConfig config;
  config.rate_hz = 10.0;
  config.max_samples = 8;
  const std::int64_t start = clock.now;
  AcquisitionService service(config, bus, std::move(sources), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());
  // THEN tick 3 ended at 550 ms: tick 4 (400 ms) is skipped, tick 5 (500 ms) runs at once,
  // late, and tick 6 is back on its own deadline — one late tick, no burst
  const std::int64_t ms = 1'000'000;
  EXPECT_EQ(script.read_times,
            (std::vector<std::int64_t>{start, start + 100 * ms, start + 200 * ms, start + 300 * ms,
                                       start + 550 * ms, start + 600 * ms, start + 700 * ms,
                                       start + 800 * ms}));
  EXPECT_EQ(service.counters().skipped_ticks, 1u);
  // AND the sequence numbers have no gap
  ASSERT_EQ(recorder.samples.size(), 8u);
  for (std::uint64_t i = 0; i < 8; ++i) {
    EXPECT_EQ(recorder.samples[i].sequence, i);
    EXPECT_EQ(recorder.samples[i].tool_id, "slow");
  }
}

TEST_F(AcquisitionServiceTest, failed_read_is_counted_and_the_sequence_is_asked_again) {
  auto source = std::make_unique<ScriptedSource>(clock, "flaky");
  ScriptedSource& script = *source;
  script.fail_at_call[2] = true;
  script.flag_all = true;
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::move(source));
  AcquisitionConfig config;
  config.max_samples = 4;
  AcquisitionService service(config, bus, std::move(sources), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());
  EXPECT_EQ(script.asked, (std::vector<std::uint64_t>{0, 1, 2, 2, 3}));
  EXPECT_EQ(service.counters().read_failures, 1u);
  EXPECT_EQ(service.counters().published, 4u);
  EXPECT_EQ(service.counters().flagged, 4u);
  // AND the final health report says so
  ASSERT_FALSE(recorder.health.empty());
  const auto& last = recorder.health.back();
  EXPECT_EQ(last.service, "mwd-acquisition");
  EXPECT_EQ(last.samples_received, 4u);
  EXPECT_EQ(last.samples_rejected, 1u);
  EXPECT_EQ(last.solutions_published, 4u);
  EXPECT_NE(last.detail.find("read_failures=1"), std::string::npos) << last.detail;
}

TEST_F(AcquisitionServiceTest, publishes_health_every_interval_on_the_pacing_clock) {
  auto source = std::make_unique<ScriptedSource>(clock, "t");
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::move(source));
  AcquisitionConfig config;
  config.rate_hz = 10.0;
  config.max_samples = 51;  // 5 s of ticks
  config.health_interval_s = 1.0;
  AcquisitionService service(config, bus, std::move(sources), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());
  // THEN reports at 1, 2, 3, 4 s and one at the end (the tick at 5 s is the last one)
  EXPECT_EQ(recorder.health.size(), 5u);
  EXPECT_EQ(recorder.health.back().solutions_published, 51u);
}

TEST_F(AcquisitionServiceTest, stops_when_every_source_has_ended) {
  auto source = std::make_unique<ScriptedSource>(clock, "t");
  source->end_at_sequence = 3;
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::move(source));
  AcquisitionService service(AcquisitionConfig{}, bus, std::move(sources), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());  // no max_samples: the end of the source ends the run
  EXPECT_EQ(recorder.samples.size(), 3u);
}

TEST_F(AcquisitionServiceTest, a_stopping_scenario_tool_ends_after_its_program) {
  // GIVEN tool-3 of three_tools.yaml: 90 s at 5 Hz, then stop
  const auto scenario = three_tools();
  auto sources = make_simulator_sources(scenario, {"tool-3"}, 0);
  ASSERT_TRUE(sources.ok());
  AcquisitionConfig config;
  config.rate_hz = scenario->rate_hz;
  AcquisitionService service(config, bus, std::move(sources).value(), clock, nullptr);
  ASSERT_TRUE(service.run({}).ok());
  EXPECT_EQ(recorder.samples.size(), 450u);
  EXPECT_EQ(recorder.samples.back().sequence, 449u);
}

TEST_F(AcquisitionServiceTest, stop_request_ends_the_run) {
  auto source = std::make_unique<ScriptedSource>(clock, "t");
  ScriptedSource& script = *source;
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::move(source));
  AcquisitionService service(AcquisitionConfig{}, bus, std::move(sources), clock, nullptr);
  ASSERT_TRUE(service.run([&] { return script.asked.size() >= 5; }).ok());
  EXPECT_EQ(script.asked.size(), 5u);
}

TEST_F(AcquisitionServiceTest, rejects_a_rate_that_is_not_positive_and_no_sources) {
  AcquisitionConfig config;
  config.rate_hz = 0.0;
  std::vector<std::unique_ptr<SampleSource>> sources;
  sources.push_back(std::make_unique<ScriptedSource>(clock, "t"));
  AcquisitionService zero_rate(config, bus, std::move(sources), clock, nullptr);
  EXPECT_EQ(zero_rate.run({}).code(), core::StatusCode::kInvalidArgument);
  AcquisitionService none(AcquisitionConfig{}, bus, {}, clock, nullptr);
  EXPECT_EQ(none.run({}).code(), core::StatusCode::kInvalidArgument);
}

TEST_F(AcquisitionServiceTest, truth_csv_rows_carry_the_true_attitude) {
  const auto scenario = three_tools();
  transport::RawSampleMsg msg;
  msg.tool_id = "tool-2";
  msg.sequence = 10;  // 2 s into a 12 deg/s spin from 0
  msg.t_sample_ns = 42;
  EXPECT_EQ(truth_csv_header(),
            "tool,sequence,t_sample_ns,inclination_deg,azimuth_magnetic_deg,toolface_deg\n");
  EXPECT_EQ(truth_csv_row(*scenario, msg), "tool-2,10,42,5.000000,270.000000,24.000000\n");
}

class PacerTest : public ::testing::Test {};

TEST_F(PacerTest, next_tick_is_on_its_absolute_deadline) {
  const Pacer pacer(1000, 100);
  const Pacer::Tick t0 = pacer.first();
  EXPECT_EQ(t0.deadline_ns, 1000);
  // On time or early: the next deadline, nothing skipped
  const Pacer::Tick t1 = pacer.next(t0, 1042);
  EXPECT_EQ(t1.index, 1u);
  EXPECT_EQ(t1.deadline_ns, 1100);
  EXPECT_EQ(t1.skipped, 0u);
  // Late by less than a period: still the next tick (it runs at once), nothing skipped
  const Pacer::Tick t2 = pacer.next(t1, 1299);
  EXPECT_EQ(t2.index, 2u);
  EXPECT_EQ(t2.deadline_ns, 1200);
  EXPECT_EQ(t2.skipped, 0u);
  // Late by 3.5 periods: resume at the latest deadline passed, the ones between are skipped
  const Pacer::Tick t3 = pacer.next(t2, 1650);
  EXPECT_EQ(t3.index, 6u);
  EXPECT_EQ(t3.deadline_ns, 1600);
  EXPECT_EQ(t3.skipped, 3u);
}

}  // namespace
}  // namespace mwd::acquisition
