// The solver's reference field from WMM: config keys, typed values over the model's, the
// reference each attitude and station used, the per-day evaluation, reference_unavailable.
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <vector>

#include <spdlog/sinks/null_sink.h>
#include <spdlog/spdlog.h>

#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/core/qc_flags.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/solver/solver_config.hpp"
#include "mwd/solver/solver_service.hpp"
#include "mwd/transport/in_process_bus.hpp"

namespace {

using mwd::solver::SolverServiceConfig;
using mwd::transport::AttitudeMsg;
using mwd::transport::RawSampleMsg;

constexpr std::int64_t kNsPerDay = 86'400'000'000'000LL;
constexpr std::int64_t kDay20260601 = 20605;  // days since 1970-01-01

mwd::core::Status parse(const std::string& text, SolverServiceConfig& config) {
  auto root = mwd::runtime::parse_yaml_text(text, "test.yaml");
  if (!root.ok()) return root.status();
  return mwd::solver::read_solver_config(*root, config, "", "test.yaml");
}

// The model's field at 80 N 0 E (a NOAA test point's site) on a UTC day, from the evaluator.
mwd::core::GeomagneticField wmm2025_at(std::int64_t day) {
  auto model = mwd::common::builtin_geomagnetic_model("wmm2025");
  EXPECT_TRUE(model.ok());
  auto field = mwd::core::evaluate_geomagnetic_field(
      *model, {80.0, 0.0, 0.0}, mwd::core::decimal_year_from_unix_ns(day * kNsPerDay));
  EXPECT_TRUE(field.ok());
  return *field;
}

TEST(SolverReferenceConfigTest, reads_the_model_and_site_and_keeps_typed_values_apart) {
  SolverServiceConfig config;
  const auto status = parse(R"(
solver: {hemisphere: from-dip}
reference: {model: wmm2020, latitude_deg: -33.5, longitude_deg: 151.25, height_m: 120,
            declination_deg: 12.5, grid_convergence_deg: 0.5}
)",
                            config);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_TRUE(config.reference_site);
  EXPECT_EQ(config.reference_site->model, "wmm2020");
  EXPECT_EQ(*config.reference_site->latitude_deg, -33.5);
  EXPECT_EQ(*config.reference_site->longitude_deg, 151.25);
  EXPECT_EQ(config.reference_site->height_m, 120.0);
  // The declination typed (it overrides the model's); field and dip left to the model, which
  // also serves hemisphere from-dip.
  EXPECT_TRUE(config.declination_typed);
  EXPECT_FALSE(config.solver.reference.total_field_nT);
  EXPECT_FALSE(config.solver.reference.dip_deg);

  SolverServiceConfig plain;
  ASSERT_TRUE(parse("reference: {total_field_nT: 50000}\n", plain).ok());
  EXPECT_FALSE(plain.reference_site);
  EXPECT_FALSE(plain.declination_typed);
}

TEST(SolverReferenceConfigTest, refuses_a_site_it_cannot_use_naming_the_key) {
  const auto message = [](const std::string& text) {
    SolverServiceConfig config;
    const auto status = parse(text, config);
    return status.ok() ? std::string("accepted") : status.message();
  };
  EXPECT_NE(message("reference: {model: wmm2025, longitude_deg: 5}\n").find("latitude_deg"),
            std::string::npos);
  EXPECT_NE(message("reference: {model: igrf, latitude_deg: 1, longitude_deg: 5}\n")
                .find("wmm2025, wmm2020"),
            std::string::npos);
  EXPECT_NE(message("reference: {latitude_deg: 91, longitude_deg: 5}\n").find("latitude_deg"),
            std::string::npos);
  EXPECT_NE(message("reference: {latitude_deg: north, longitude_deg: 5}\n").find("line 1"),
            std::string::npos);
  EXPECT_NE(message("reference: {latitude_deg: 1, longitude_deg: 5, total_field_nT: 50000, "
                    "dip_deg: 60, declination_deg: 1}\n")
                .find("gives nothing"),
            std::string::npos);
  EXPECT_NE(message("reference: {modle: wmm2025}\n").find("modle"), std::string::npos);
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

class SolverReferenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    common_site_.latitude_deg = 80.0;
    common_site_.longitude_deg = 0.0;
    config_.reference_site = common_site_;
    config_.stillness.window_samples = 10;
    attitude_subscription_ = std::move(bus_.subscribe<AttitudeMsg>(attitudes_.handler())).value();
    survey_subscription_ =
        std::move(bus_.subscribe<mwd::transport::SurveyStationMsg>(surveys_.handler())).value();
  }

  std::unique_ptr<mwd::solver::SolverService> start_service() {
    auto service = std::make_unique<mwd::solver::SolverService>(
        bus_, config_,
        std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::null_sink_mt>()));
    EXPECT_TRUE(service->start().ok());
    return service;
  }

  // A still tool at 100 Hz from `t0_ns`, in the field `earth`.
  void publish_still(const std::string& tool, std::int64_t t0_ns, int count,
                     const mwd::core::EarthField& earth) {
    mwd::core::SensorSimulator sim(earth, {});
    for (int i = 0; i < count; ++i) {
      const auto s = sim.sample({35.0, 120.0, 45.0});
      RawSampleMsg msg;
      msg.tool_id = tool;
      msg.sequence = next_sequence_++;
      msg.t_sample_ns = t0_ns + i * 10'000'000LL;
      msg.alpha_x_deg = s.inclinometer.alpha_x_deg;
      msg.alpha_y_deg = s.inclinometer.alpha_y_deg;
      msg.mag_counts = {s.mag_counts.x(), s.mag_counts.y(), s.mag_counts.z()};
      msg.mag_counts_per_gauss = 1300.0;
      ASSERT_TRUE(samples_->write(msg).ok());
    }
  }

  mwd::common::ReferenceSite common_site_;
  SolverServiceConfig config_;
  mwd::transport::InProcessBus bus_;
  Collector<AttitudeMsg> attitudes_;
  Collector<mwd::transport::SurveyStationMsg> surveys_;
  std::unique_ptr<mwd::transport::Subscription> attitude_subscription_, survey_subscription_;
  std::unique_ptr<mwd::transport::Writer<RawSampleMsg>> samples_ =
      std::move(bus_.writer<RawSampleMsg>()).value();
  std::uint64_t next_sequence_ = 0;
};

TEST_F(SolverReferenceTest, true_azimuth_is_magnetic_plus_the_models_declination_of_the_day) {
  // GIVEN a solver with WMM2025 at 80 N 0 E, and a tool in that very field on 2026-06-01
  const auto field = wmm2025_at(kDay20260601);
  auto service = start_service();
  // WHEN it sends 20 still samples at 100 Hz
  publish_still("tool-1", kDay20260601 * kNsPerDay + 3'600'000'000'000LL, 20,
                {field.total_nT, field.inclination_deg, 1.0});
  // THEN every attitude's true azimuth is magnetic + the model's declination, its field and dip
  // pass QC against the model's, and it says which reference it used
  ASSERT_EQ(attitudes_.messages.size(), 20u);
  for (const AttitudeMsg& a : attitudes_.messages) {
    EXPECT_NEAR(a.azimuth_magnetic_deg, 120.0, 1e-6);
    EXPECT_NEAR(std::remainder(a.azimuth_true_deg - a.azimuth_magnetic_deg, 360.0),
                field.declination_deg, 1e-9);
    EXPECT_EQ(a.qc, mwd::core::kQcOk) << mwd::core::qc_to_string(a.qc);
    EXPECT_NEAR(a.total_field_nT, field.total_nT, 1e-6);
    EXPECT_EQ(a.reference_source, "wmm2025");
  }
  // AND the station too; the model was evaluated once for the day, not per sample
  ASSERT_EQ(surveys_.messages.size(), 1u);
  EXPECT_EQ(surveys_.messages[0].attitude.reference_source, "wmm2025");
  EXPECT_NEAR(std::remainder(surveys_.messages[0].attitude.azimuth_true_deg - 120.0, 360.0),
              field.declination_deg, 1e-6);
  EXPECT_EQ(service->counters().reference_evaluations, 1u);
  EXPECT_NE(service->health_detail().find("reference=wmm2025@80.0000,0.0000,0m:F,I,D"),
            std::string::npos)
      << service->health_detail();
  EXPECT_NE(service->health_detail().find("reference_unavailable=0"), std::string::npos);
}

TEST_F(SolverReferenceTest, a_typed_declination_overrides_the_models) {
  // GIVEN a typed declination, field and dip from the model
  config_.solver.reference.declination_deg = -4.25;
  config_.declination_typed = true;
  const auto field = wmm2025_at(kDay20260601);
  auto service = start_service();
  publish_still("tool-1", kDay20260601 * kNsPerDay, 3,
                {field.total_nT, field.inclination_deg, 1.0});
  // THEN the true azimuth uses the typed declination; the field is still checked
  ASSERT_EQ(attitudes_.messages.size(), 3u);
  EXPECT_NEAR(attitudes_.messages[0].azimuth_true_deg, 120.0 - 4.25, 1e-6);
  EXPECT_EQ(attitudes_.messages[0].qc, mwd::core::kQcOk);
  EXPECT_EQ(attitudes_.messages[0].reference_source, "wmm2025");
  EXPECT_NE(service->health_detail().find("reference=wmm2025@80.0000,0.0000,0m:F,I "),
            std::string::npos)
      << service->health_detail();
}

TEST_F(SolverReferenceTest, samples_dated_outside_the_model_are_flagged_and_counted) {
  // GIVEN one tool's samples on two days in the model's window, and one's in 2031
  const auto field = wmm2025_at(kDay20260601);
  const mwd::core::EarthField earth{field.total_nT, field.inclination_deg, 1.0};
  auto service = start_service();
  publish_still("tool-1", kDay20260601 * kNsPerDay, 3, earth);
  publish_still("tool-1", (kDay20260601 + 1) * kNsPerDay, 3, earth);
  const std::int64_t day_2031 = kDay20260601 + 5 * 365;
  publish_still("tool-2", day_2031 * kNsPerDay, 4, earth);
  // THEN tool-2's attitudes have no true or grid azimuth, are flagged and say "none"; their
  // magnetic angles stand
  ASSERT_EQ(attitudes_.messages.size(), 10u);
  for (const AttitudeMsg& a : attitudes_.messages) {
    if (a.tool_id == "tool-1") {
      EXPECT_EQ(a.reference_source, "wmm2025");
      EXPECT_EQ(a.qc, mwd::core::kQcOk);
      continue;
    }
    EXPECT_EQ(a.reference_source, "none");
    EXPECT_EQ(a.qc & mwd::core::kQcReferenceUnavailable, mwd::core::kQcReferenceUnavailable);
    EXPECT_TRUE(std::isnan(a.azimuth_true_deg));
    EXPECT_TRUE(std::isnan(a.azimuth_grid_deg));
    EXPECT_NEAR(a.azimuth_magnetic_deg, 120.0, 1e-6);
  }
  // AND counted: 4 unavailable, one evaluation per tool and day
  const auto counters = service->counters();
  EXPECT_EQ(counters.reference_unavailable, 4u);
  EXPECT_EQ(counters.reference_evaluations, 3u);
  EXPECT_NE(service->health_detail().find("reference_unavailable=4"), std::string::npos);
}

TEST_F(SolverReferenceTest, without_a_site_the_typed_values_are_used_and_said) {
  config_.reference_site.reset();
  config_.solver.reference.declination_deg = 2.0;
  auto service = start_service();
  publish_still("tool-1", 0, 2, {});
  ASSERT_EQ(attitudes_.messages.size(), 2u);
  EXPECT_EQ(attitudes_.messages[0].reference_source, "typed");
  EXPECT_NEAR(attitudes_.messages[0].azimuth_true_deg, 122.0, 1e-6);
  EXPECT_NE(service->health_detail().find("reference=typed"), std::string::npos);
}

}  // namespace
