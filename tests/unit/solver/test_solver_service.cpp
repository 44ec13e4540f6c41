// SolverService over the in-process bus: what it publishes for good, bad and unknown samples.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <vector>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "mwd/acquisition/simulator_source.hpp"
#include "mwd/core/angles.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/solver/solver_service.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace {

using mwd::core::TrueAttitude;
using mwd::transport::AttitudeMsg;
using mwd::transport::RawSampleMsg;

double angle_error_deg(double a, double b) {
  return std::abs(std::remainder(a - b, 360.0));
}

template <typename Msg>
struct Collector {
  std::mutex mutex;
  std::vector<Msg> messages;
  mwd::transport::Handler<Msg> handler() {
    return [this](const Msg& m, const mwd::transport::ReceiveInfo&) {
      const std::lock_guard<std::mutex> lock(mutex);
      messages.push_back(m);
    };
  }
};

// The acquisition's own conversion, read at `counts_per_gauss`.
RawSampleMsg make_sample(const std::string& tool, std::uint64_t sequence,
                         const mwd::core::SimulatedSample& sim, double counts_per_gauss) {
  mwd::core::SensorErrorModel gain;
  gain.mag_counts_per_gauss = counts_per_gauss;
  RawSampleMsg msg = mwd::acquisition::to_raw_sample(sim, gain, mwd::messages::kUndefined);
  msg.tool_id = tool;
  msg.sequence = sequence;
  msg.t_sample_ns = static_cast<std::int64_t>(sequence) * 10'000'000;
  return msg;
}

class SolverServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.solver.reference.total_field_nT = 50000.0;
    config_.solver.reference.dip_deg = 60.0;
    config_.health_interval = std::chrono::milliseconds(50);
    attitude_subscription_ =
        std::move(bus_.subscribe<mwd::transport::AttitudeMsg>(attitudes_.handler())).value();
    survey_subscription_ =
        std::move(bus_.subscribe<mwd::transport::SurveyStationMsg>(surveys_.handler())).value();
    health_subscription_ =
        std::move(bus_.subscribe<mwd::transport::ServiceHealthMsg>(health_.handler())).value();
    auto writer = bus_.writer<mwd::transport::RawSampleMsg>();
    ASSERT_TRUE(writer.ok());
    samples_ = std::move(writer).value();
  }

  std::unique_ptr<mwd::solver::SolverService> start_service() {
    auto service = std::make_unique<mwd::solver::SolverService>(
        bus_, config_,
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>()));
    EXPECT_TRUE(service->start().ok());
    return service;
  }

  void publish(const RawSampleMsg& msg) { ASSERT_TRUE(samples_->write(msg).ok()); }

  mwd::solver::SolverServiceConfig config_;
  mwd::transport::InProcessBus bus_;
  Collector<AttitudeMsg> attitudes_;
  Collector<mwd::transport::SurveyStationMsg> surveys_;
  Collector<mwd::transport::ServiceHealthMsg> health_;
  std::unique_ptr<mwd::transport::Subscription> attitude_subscription_, survey_subscription_,
      health_subscription_;
  std::unique_ptr<mwd::transport::Writer<RawSampleMsg>> samples_;
};

TEST_F(SolverServiceTest, solves_every_sample_of_a_grid_to_the_true_attitude) {
  // GIVEN a solver and a noise-free tool visiting a grid of attitudes (no gravity toolface
  // switch involved: inclination from 5 deg)
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  std::vector<TrueAttitude> truth;
  for (double inc = 5.0; inc <= 85.0; inc += 20.0) {
    for (double az = 0.0; az < 360.0; az += 45.0) {
      for (double tf = 0.0; tf < 360.0; tf += 90.0) truth.push_back({inc, az, tf});
    }
  }
  // WHEN every attitude is published as one raw sample
  for (std::size_t i = 0; i < truth.size(); ++i) {
    publish(make_sample("tool-1", i, sim.sample(truth[i]), 1300.0));
  }
  // THEN one attitude per sample, in order, matches its truth
  ASSERT_EQ(attitudes_.messages.size(), truth.size());
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const AttitudeMsg& a = attitudes_.messages[i];
    EXPECT_EQ(a.sequence, i);
    EXPECT_EQ(a.tool_id, "tool-1");
    EXPECT_EQ(a.qc & mwd::core::kQcInvalidatingMask, 0u);
    EXPECT_NEAR(a.inclination_deg, truth[i].inclination_deg, 1e-6);
    EXPECT_LT(angle_error_deg(a.azimuth_magnetic_deg, truth[i].azimuth_magnetic_deg), 1e-6);
    EXPECT_LT(angle_error_deg(a.toolface_deg, truth[i].toolface_deg), 1e-6);
    EXPECT_EQ(a.toolface_kind, 0);
    EXPECT_NEAR(a.total_field_nT, 50000.0, 1e-6);
    EXPECT_NEAR(a.dip_deg, 60.0, 1e-6);
    EXPECT_EQ(a.model, "exact");
  }
  EXPECT_EQ(service->counters().solutions_published, truth.size());
  EXPECT_EQ(service->counters().samples_rejected, 0u);
}

TEST_F(SolverServiceTest, switches_to_magnetic_toolface_below_two_degrees_per_tool) {
  // GIVEN two tools, one near vertical and one at 30 deg, interleaved
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  for (std::uint64_t i = 0; i < 10; ++i) {
    publish(make_sample("near-vertical", i, sim.sample({1.0, 120.0, 40.0}), 1300.0));
    publish(make_sample("inclined", i, sim.sample({30.0, 120.0, 40.0}), 1300.0));
  }
  // THEN each tool keeps its own toolface kind: magnetic (GTF + Az) and gravity
  ASSERT_EQ(attitudes_.messages.size(), 20u);
  for (const AttitudeMsg& a : attitudes_.messages) {
    if (a.tool_id == "near-vertical") {
      EXPECT_EQ(a.toolface_kind, 1);
      EXPECT_LT(angle_error_deg(a.toolface_deg, 160.0), 1e-6);
    } else {
      EXPECT_EQ(a.toolface_kind, 0);
      EXPECT_LT(angle_error_deg(a.toolface_deg, 40.0), 1e-6);
    }
  }
}

TEST_F(SolverServiceTest, flags_and_counts_a_sample_with_nan_without_any_angle) {
  // GIVEN a sample whose inclinometer reading is NaN
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  RawSampleMsg bad = make_sample("tool-1", 0, sim.sample({30.0, 10.0, 0.0}), 1300.0);
  bad.alpha_x_deg = std::nan("");
  // WHEN it is published
  publish(bad);
  // THEN an attitude is published (the log keeps it), flagged, with every angle undefined
  ASSERT_EQ(attitudes_.messages.size(), 1u);
  const AttitudeMsg& a = attitudes_.messages[0];
  EXPECT_NE(a.qc & mwd::core::kQcNonFinite, 0u);
  EXPECT_TRUE(std::isnan(a.inclination_deg));
  EXPECT_TRUE(std::isnan(a.azimuth_magnetic_deg));
  EXPECT_TRUE(std::isnan(a.toolface_deg));
  EXPECT_EQ(service->counters().samples_rejected, 1u);
}

TEST_F(SolverServiceTest, saturated_magnetometer_gives_inclination_but_no_azimuth) {
  // GIVEN a sample whose magnetometer reported overflow
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  RawSampleMsg saturated = make_sample("tool-1", 0, sim.sample({30.0, 10.0, 50.0}), 1300.0);
  saturated.mag_counts[2] = mwd::core::kHmc5843OverflowCount;
  saturated.magnetometer_status = mwd::core::kMagnetometerOverflow;
  // WHEN it is published
  publish(saturated);
  // THEN the inclination stands, the magnetic angles are undefined and it counts as rejected
  ASSERT_EQ(attitudes_.messages.size(), 1u);
  const AttitudeMsg& a = attitudes_.messages[0];
  EXPECT_NE(a.qc & mwd::core::kQcMagnetometerSaturated, 0u);
  EXPECT_NEAR(a.inclination_deg, 30.0, 1e-6);
  EXPECT_TRUE(std::isnan(a.azimuth_magnetic_deg));
  EXPECT_EQ(service->counters().samples_rejected, 1u);
}

TEST_F(SolverServiceTest, drops_and_counts_samples_of_a_tool_not_served) {
  // GIVEN a solver that serves tool-1 only
  config_.tools = {"tool-1"};
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  // WHEN tool-1 and an unknown tool publish
  publish(make_sample("tool-1", 0, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  publish(make_sample("stranger", 0, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  publish(make_sample("stranger", 1, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  // THEN only tool-1 is solved; the stranger's samples are counted
  ASSERT_EQ(attitudes_.messages.size(), 1u);
  EXPECT_EQ(attitudes_.messages[0].tool_id, "tool-1");
  EXPECT_EQ(service->counters().unknown_tools, 2u);
  EXPECT_EQ(service->counters().samples_received, 3u);
}

TEST_F(SolverServiceTest, applies_a_durable_calibration_published_before_it_started) {
  // GIVEN a tool with hard iron, and its calibration published before the solver starts
  mwd::core::SensorErrorModel errors;
  errors.hard_iron_nT = {3000.0, -2000.0, 1500.0};
  mwd::core::SensorSimulator sim({}, errors);
  mwd::core::MagCalibration calibration = mwd::core::MagCalibration::from_gain(1300.0);
  calibration.offset_counts = errors.hard_iron_nT * 1300.0 / 100000.0;
  calibration.method = "test";
  auto writer = std::move(bus_.writer<mwd::transport::MagCalibrationMsg>()).value();
  ASSERT_TRUE(writer->write(mwd::solver::to_mag_calibration_msg(calibration, "tool-1", 1)).ok());
  auto service = start_service();
  // WHEN a sample arrives
  publish(make_sample("tool-1", 0, sim.sample({45.0, 200.0, 300.0}), 1300.0));
  publish(make_sample("tool-2", 0, sim.sample({45.0, 200.0, 300.0}), 1300.0));
  // THEN tool-1's field is corrected; tool-2 (no calibration) keeps the hard iron
  ASSERT_EQ(attitudes_.messages.size(), 2u);
  EXPECT_LT(angle_error_deg(attitudes_.messages[0].azimuth_magnetic_deg, 200.0), 1e-6);
  EXPECT_NEAR(attitudes_.messages[0].total_field_nT, 50000.0, 1e-6);
  EXPECT_GT(std::abs(attitudes_.messages[1].total_field_nT - 50000.0), 500.0);
  EXPECT_EQ(service->counters().calibrations_applied, 1u);
}

TEST_F(SolverServiceTest, a_flood_of_tools_not_served_makes_no_state) {
  // GIVEN a solver that serves tool-1 only
  config_.tools = {"tool-1"};
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  const auto reading = sim.sample({30.0, 10.0, 0.0});
  // WHEN 3000 other ids publish around tool-1's samples
  for (std::uint64_t n = 0; n < 3000; ++n) {
    publish(make_sample("stranger-" + std::to_string(n), 0, reading, 1300.0));
    if (n % 100 == 0) publish(make_sample("tool-1", n / 100, reading, 1300.0));
  }
  // THEN each is counted, none is solved and none has state
  EXPECT_EQ(service->counters().unknown_tools, 3000u);
  EXPECT_EQ(attitudes_.messages.size(), 30u);
  EXPECT_EQ(service->active_tools(), 1u);
  EXPECT_NE(service->health_detail().find("tools_active=1 "), std::string::npos);
}

TEST_F(SolverServiceTest, an_idle_tool_is_released_and_served_again_from_scratch) {
  // GIVEN a solver with a ten-second idle timeout and a calibration of tool-1 from the bus
  config_.tool_idle_timeout = std::chrono::seconds(10);
  mwd::core::SensorErrorModel errors;
  errors.hard_iron_nT = {3000.0, -2000.0, 1500.0};
  mwd::core::SensorSimulator sim({}, errors);
  mwd::core::MagCalibration calibration = mwd::core::MagCalibration::from_gain(1300.0);
  calibration.offset_counts = errors.hard_iron_nT * 1300.0 / 100000.0;
  auto service = start_service();
  service->on_calibration(mwd::solver::to_mag_calibration_msg(calibration, "tool-1", 1));
  const auto reading = sim.sample({45.0, 200.0, 300.0});
  publish(make_sample("tool-1", 1, reading, 1300.0));
  publish(make_sample("tool-2", 1, reading, 1300.0));
  const auto after_samples = std::chrono::steady_clock::now();
  // WHEN the time passes the timeout for tool-1's and tool-2's last samples, less and more
  EXPECT_EQ(service->release_idle_tools(after_samples + std::chrono::seconds(9)), 0u);
  EXPECT_EQ(service->active_tools(), 2u);
  EXPECT_EQ(service->release_idle_tools(after_samples + std::chrono::seconds(10)), 2u);
  // THEN both are released and counted
  EXPECT_EQ(service->active_tools(), 0u);
  EXPECT_EQ(service->counters().tools_released, 2u);
  EXPECT_NE(service->health_detail().find("tools_active=0 tools_released=2 "), std::string::npos);
  // AND tool-1 back is served from scratch (a new sequence track: no gap across the silence)
  // with its calibration, which a release keeps
  publish(make_sample("tool-1", 500, reading, 1300.0));
  ASSERT_EQ(attitudes_.messages.size(), 3u);
  EXPECT_NEAR(attitudes_.messages[2].total_field_nT, 50000.0, 1e-6);
  EXPECT_EQ(service->counters().sequence_gaps, 0u);
  EXPECT_EQ(service->active_tools(), 1u);
}

TEST_F(SolverServiceTest, refuses_a_calibration_with_a_singular_matrix) {
  auto service = start_service();
  mwd::transport::MagCalibrationMsg bad;
  bad.tool_id = "tool-1";
  bad.matrix = {1, 0, 0, 0, 0, 0, 0, 0, 1};
  service->on_calibration(bad);
  EXPECT_EQ(service->counters().calibrations_refused, 1u);
  EXPECT_EQ(service->counters().calibrations_applied, 0u);
}

TEST_F(SolverServiceTest, publishes_one_survey_station_per_still_period) {
  // GIVEN a short stillness window
  config_.stillness.window_samples = 10;
  auto service = start_service();
  mwd::core::SensorErrorModel errors;
  errors.inclinometer_noise_deg = 0.005;
  errors.mag_noise_nT = 20.0;
  mwd::core::SensorSimulator sim({}, errors);
  std::uint64_t seq = 0;
  // WHEN the tool holds still for 25 samples, moves, and holds still again for 12
  for (int i = 0; i < 25; ++i)
    publish(make_sample("tool-1", seq++, sim.sample({20.0, 75.0, 10.0}), 1300.0));
  publish(make_sample("tool-1", seq++, sim.sample({25.0, 80.0, 60.0}), 1300.0));
  for (int i = 0; i < 12; ++i)
    publish(make_sample("tool-1", seq++, sim.sample({30.0, 85.0, 100.0}), 1300.0));
  // THEN two stations, at the two held attitudes
  ASSERT_EQ(surveys_.messages.size(), 2u);
  EXPECT_NEAR(surveys_.messages[0].attitude.inclination_deg, 20.0, 0.05);
  EXPECT_LT(angle_error_deg(surveys_.messages[0].attitude.azimuth_magnetic_deg, 75.0), 0.3);
  EXPECT_EQ(surveys_.messages[0].sample_count, 10u);
  EXPECT_NEAR(surveys_.messages[1].attitude.inclination_deg, 30.0, 0.05);
  EXPECT_EQ(surveys_.messages[1].tool_id, "tool-1");
}

TEST_F(SolverServiceTest, counts_sequence_gaps_and_reports_health_on_stop) {
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  for (std::uint64_t seq : {0u, 1u, 5u, 6u, 2u}) {
    publish(make_sample("tool-1", seq, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  }
  service->stop();
  const auto counters = service->counters();
  EXPECT_EQ(counters.sequence_gaps, 3u);
  EXPECT_EQ(counters.out_of_order, 1u);
  ASSERT_FALSE(health_.messages.empty());
  const auto& last = health_.messages.back();
  EXPECT_EQ(last.service, "mwd-solver");
  EXPECT_EQ(last.samples_received, 5u);
  EXPECT_EQ(last.solutions_published, 5u);
  EXPECT_NE(last.detail.find("sequence_gaps=3"), std::string::npos);
  // AND the raw sequences never received are reported as a range, shrunk by the late sample 2
  EXPECT_NE(last.detail.find(" raw_missing=2 raw_gaps=tool-1:3-4 unpublished=none"),
            std::string::npos)
      << last.detail;
}

TEST_F(SolverServiceTest, a_tool_numbering_again_from_zero_is_a_restart_not_a_gap) {
  // GIVEN a tool that sent sequences 0..9, then 14 (4 lost)
  auto service = start_service();
  mwd::core::SensorSimulator sim({}, {});
  for (std::uint64_t seq = 0; seq < 10; ++seq) {
    publish(make_sample("tool-1", seq, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  }
  publish(make_sample("tool-1", 14, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  // WHEN its acquisition restarts and numbers from 0 again, sampling later than before
  for (std::uint64_t seq = 0; seq < 3; ++seq) {
    auto sample = make_sample("tool-1", seq, sim.sample({30.0, 10.0, 0.0}), 1300.0);
    sample.t_sample_ns += 1'000'000'000;
    publish(sample);
  }
  // AND a sample of the first run arrives twice
  publish(make_sample("tool-1", 5, sim.sample({30.0, 10.0, 0.0}), 1300.0));
  service->stop();
  // THEN the restart opens no gap: only 10-13 are missing; the duplicate is counted
  const auto counters = service->counters();
  EXPECT_EQ(counters.sequence_gaps, 4u);
  EXPECT_EQ(counters.sequence_restarts, 1u);
  EXPECT_EQ(counters.out_of_order, 2u);
  ASSERT_FALSE(health_.messages.empty());
  EXPECT_NE(health_.messages.back().detail.find(" raw_missing=4 raw_gaps=tool-1:10-13 "),
            std::string::npos)
      << health_.messages.back().detail;
  EXPECT_EQ(attitudes_.messages.size(), 15u);  // every sample received is solved and published
}

TEST_F(SolverServiceTest, a_restarted_solver_puts_the_journaled_solutions_in_its_kept_history) {
  // GIVEN a solver with a journal that solved samples of two tools, then went (its process
  // killed: the journal file is all that is left of it)
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mwd-solver-journal-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  config_.journal_path = (dir / "solver.journal").string();
  config_.journal_solutions = 64;
  mwd::core::SensorSimulator sim({}, {});
  {
    auto first = start_service();
    for (std::uint64_t i = 0; i < 30; ++i) {
      publish(make_sample("tool-1", i, sim.sample({20.0 + i, 100.0, 50.0}), 1300.0));
      publish(make_sample("tool-2", i, sim.sample({40.0, 100.0 + i, 50.0}), 1300.0));
    }
  }
  ASSERT_EQ(attitudes_.messages.size(), 60u);
  // WHEN the next solver starts on that journal, serving only tool-1 now, with a history reader
  Collector<AttitudeMsg> history;
  auto history_subscription = std::move(bus_.subscribe_attitude_history(history.handler())).value();
  config_.tools = {"tool-1"};
  auto second = start_service();
  // THEN before any sample, its kept history holds the newest 64 of tool-1's (all 30 of them),
  // exactly as they were published; tool-2's are counted as not served
  ASSERT_EQ(history.messages.size(), 30u);
  std::size_t i = 0;
  for (const AttitudeMsg& published : attitudes_.messages) {
    if (published.tool_id != "tool-1") continue;
    const AttitudeMsg& kept = history.messages[i++];
    EXPECT_EQ(kept.sequence, published.sequence);
    EXPECT_EQ(kept.t_sample_ns, published.t_sample_ns);
    EXPECT_EQ(kept.inclination_deg, published.inclination_deg);
    EXPECT_EQ(kept.azimuth_magnetic_deg, published.azimuth_magnetic_deg);
    EXPECT_EQ(kept.toolface_deg, published.toolface_deg);
    EXPECT_EQ(kept.qc, published.qc);
  }
  EXPECT_EQ(attitudes_.messages.size(), 60u);  // nothing again on the live topic
  const auto counters = second->counters();
  EXPECT_EQ(counters.journal_recovered, 30u);
  EXPECT_EQ(counters.journal_expired, 30u);
  EXPECT_EQ(counters.journal_cut, 0u);
  EXPECT_NE(second->health_detail().find(
                "journal_recovered=30 journal_cut=0 journal_expired=30 journal_errors=0"),
            std::string::npos)
      << second->health_detail();
  // AND the tool it restored is released like any quiet tool
  EXPECT_EQ(second->active_tools(), 1u);
  EXPECT_EQ(second->release_idle_tools(std::chrono::steady_clock::now() + std::chrono::minutes(11)),
            1u);
  // AND a third solver on the same journal while this one runs is refused
  auto third = std::make_unique<mwd::solver::SolverService>(
      bus_, config_,
      std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>()));
  const mwd::core::Status refused = third->start();
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.message().find("in use by another process"), std::string::npos)
      << refused.message();
  third.reset();
  second.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
