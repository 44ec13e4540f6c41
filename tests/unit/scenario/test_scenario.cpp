// Scenario files: the shipped ones parse, every kind of bad file fails with a clear message,
// and the attitude programs give the attitude they describe.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mwd/scenario/scenario.hpp"

namespace mwd::scenario {
namespace {

const std::string kMinimal = R"(
rate_hz: 4
tools:
  - id: t1
    program:
      - {inclination_deg: 10, azimuth_deg: 20, toolface_deg: 30, hold_s: 5}
)";

core::Result<Scenario> parse(const std::string& text) {
  return load_scenario_text(text, "test.yaml");
}

// Fails, and the message contains every fragment.
void expect_rejected(const std::string& text, const std::vector<std::string>& fragments) {
  auto s = parse(text);
  ASSERT_FALSE(s.ok()) << "accepted:\n" << text;
  for (const auto& f : fragments) {
    EXPECT_NE(s.status().message().find(f), std::string::npos)
        << "message '" << s.status().message() << "' lacks '" << f << "'";
  }
}

class ScenarioTest : public ::testing::Test {};

TEST_F(ScenarioTest, parses_the_demo_scenario_file) {
  // GIVEN deploy/scenarios/demo.yaml
  auto s = load_scenario_file(std::string(MWD_SCENARIO_DIR) + "/demo.yaml");
  // THEN one tool with a program that starts at the paper's figure-7 attitude, spins, holds
  // still for a survey and goes below the 2 deg toolface switch
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_DOUBLE_EQ(s->rate_hz, 10.0);
  ASSERT_EQ(s->tools.size(), 1u);
  const ToolProgram& tool = s->tools[0];
  EXPECT_EQ(tool.tool_id, "tool-1");
  EXPECT_EQ(tool.at_end, AtEnd::kLoop);
  EXPECT_DOUBLE_EQ(tool.segments.front().inclination_deg, 30.0);
  EXPECT_DOUBLE_EQ(tool.segments.front().azimuth_deg, 89.4);
  bool has_spin = false, has_survey_hold = false, below_switch = false;
  for (const auto& seg : tool.segments) {
    has_spin |= seg.kind == AttitudeSegment::Kind::kSpin;
    has_survey_hold |= seg.kind == AttitudeSegment::Kind::kHold && seg.hold_s >= 20.0;
    below_switch |= seg.kind == AttitudeSegment::Kind::kHold && seg.inclination_deg < 2.0;
  }
  EXPECT_TRUE(has_spin);
  EXPECT_TRUE(below_switch);
  EXPECT_TRUE(has_survey_hold);
  EXPECT_TRUE(s->errors.quantize_inclinometer);
  EXPECT_DOUBLE_EQ(s->errors.mag_counts_per_gauss, 1300.0);  // gain 1
}

TEST_F(ScenarioTest, parses_the_three_tools_scenario_file) {
  auto s = load_scenario_file(std::string(MWD_SCENARIO_DIR) + "/three_tools.yaml");
  ASSERT_TRUE(s.ok()) << s.status().message();
  ASSERT_EQ(s->tools.size(), 3u);
  EXPECT_EQ(s->tools[0].tool_id, "tool-1");
  EXPECT_EQ(s->tools[1].tool_id, "tool-2");
  EXPECT_EQ(s->tools[2].tool_id, "tool-3");
  EXPECT_EQ(s->tools[2].at_end, AtEnd::kStop);
  EXPECT_DOUBLE_EQ(s->earth.dip_deg, 65.0);
  EXPECT_DOUBLE_EQ(s->declination_deg, 3.5);
}

TEST_F(ScenarioTest, embedded_scenario_is_the_demo_file) {
  std::ifstream in(std::string(MWD_SCENARIO_DIR) + "/demo.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_EQ(std::string(embedded_demo_scenario()), text.str());
  auto s = load_embedded_demo_scenario();
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->tools[0].tool_id, "tool-1");
}

TEST_F(ScenarioTest, reads_every_field_of_the_sensor_error_model) {
  auto s = parse(R"(
rate_hz: 20
seed: 99
temperature_c: 80
earth: {total_field_nT: 48000, dip_deg: -30, declination_deg: -4.5, gravity_g: 0.99}
errors:
  inclinometer: {quantize: true, lsb_deg: 0.05, noise_deg: 0.02, bias_deg: [0.1, -0.2]}
  magnetometer:
    counts_per_gauss: 970
    quantize: true
    noise_nT: 40
    hard_iron_nT: [100, -200, 300]
    soft_iron: [[1.1, 0.01, 0.02], [0.03, 0.9, 0.04], [0.05, 0.06, 1.2]]
    misalignment_deg: [0.5, -0.6, 0.7]
tools:
  - id: t1
    at_end: hold
    program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_DOUBLE_EQ(s->rate_hz, 20.0);
  EXPECT_EQ(s->seed, 99u);
  EXPECT_DOUBLE_EQ(s->temperature_c, 80.0);
  EXPECT_DOUBLE_EQ(s->earth.total_field_nT, 48000.0);
  EXPECT_DOUBLE_EQ(s->earth.dip_deg, -30.0);
  EXPECT_DOUBLE_EQ(s->earth.gravity_g, 0.99);
  EXPECT_DOUBLE_EQ(s->declination_deg, -4.5);
  const core::SensorErrorModel& e = s->errors;
  EXPECT_TRUE(e.quantize_inclinometer);
  EXPECT_DOUBLE_EQ(e.inclinometer_lsb_deg, 0.05);
  EXPECT_DOUBLE_EQ(e.inclinometer_noise_deg, 0.02);
  EXPECT_DOUBLE_EQ(e.inclinometer_bias_deg.x(), 0.1);
  EXPECT_DOUBLE_EQ(e.inclinometer_bias_deg.y(), -0.2);
  EXPECT_DOUBLE_EQ(e.mag_counts_per_gauss, 970.0);
  EXPECT_TRUE(e.quantize_magnetometer);
  EXPECT_DOUBLE_EQ(e.mag_noise_nT, 40.0);
  EXPECT_EQ(e.hard_iron_nT, Eigen::Vector3d(100, -200, 300));
  Eigen::Matrix3d soft;
  soft << 1.1, 0.01, 0.02, 0.03, 0.9, 0.04, 0.05, 0.06, 1.2;
  EXPECT_EQ(e.soft_iron, soft);
  EXPECT_EQ(e.mag_misalignment_deg, Eigen::Vector3d(0.5, -0.6, 0.7));
  EXPECT_EQ(s->tools[0].at_end, AtEnd::kHold);
}

TEST_F(ScenarioTest, magnetometer_gain_code_sets_counts_per_gauss) {
  auto s = parse(R"(
rate_hz: 1
errors: {magnetometer: {gain: 7}}
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)");
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_DOUBLE_EQ(s->errors.mag_counts_per_gauss, 280.0);
}

TEST_F(ScenarioTest, rejects_unknown_keys_naming_them) {
  expect_rejected("rate_hz: 4\nrate: 5\n" + kMinimal.substr(kMinimal.find("tools")),
                  {"test.yaml", "unknown key", "rate"});
  expect_rejected(R"(
rate_hz: 4
errors: {magnetometer: {noise_nt: 5}}
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"errors.magnetometer", "noise_nt"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface: 0, hold_s: 1}]}]
)",
                  {"tools[0].program[0]", "toolface"});
}

TEST_F(ScenarioTest, rejects_bad_types_naming_the_key) {
  expect_rejected("rate_hz: fast\n" + kMinimal.substr(kMinimal.find("tools")), {"rate_hz"});
  expect_rejected(R"(
rate_hz: 4
errors: {inclinometer: {bias_deg: [0.1]}}
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"bias_deg", "2 numbers"});
  expect_rejected(R"(
rate_hz: 4
errors: {inclinometer: {quantize: maybe}}
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"quantize"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: [1], azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"inclination_deg"});
  expect_rejected("rate_hz: 4\ntools: {id: a}\n", {"tools", "non-empty list"});
}

TEST_F(ScenarioTest, rejects_negative_or_zero_rate_and_durations) {
  expect_rejected("rate_hz: -5\n" + kMinimal.substr(kMinimal.find("tools")), {"rate_hz", "-5"});
  expect_rejected("rate_hz: 0\n" + kMinimal.substr(kMinimal.find("tools")), {"rate_hz"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: -1}]}]
)",
                  {"hold_s", "negative"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{spin: {inclination_deg: 5, azimuth_deg: 0, toolface_from_deg: 0,
                                  toolface_to_deg: 90, rate_deg_s: -3}}]}]
)",
                  {"rate_deg_s", "positive"});
}

TEST_F(ScenarioTest, rejects_an_empty_or_missing_tool_list) {
  expect_rejected("rate_hz: 4\ntools: []\n", {"tools", "non-empty"});
  expect_rejected("rate_hz: 4\n", {"tools"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: []}]
)",
                  {"program", "non-empty"});
}

TEST_F(ScenarioTest, rejects_inconsistent_programs) {
  expect_rejected(R"(
rate_hz: 4
tools:
  - {id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}
  - {id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}
)",
                  {"duplicate", "'a'"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, ramp_s: 2}]}]
)",
                  {"first segment"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: 190, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"inclination_deg", "[0, 180]"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0}]}]
)",
                  {"no duration"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: "a,b", program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"commas"});
  expect_rejected(R"(
rate_hz: 4
tools: [{id: a, at_end: rewind,
         program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"at_end", "rewind"});
  expect_rejected(R"(
rate_hz: 4
errors: {magnetometer: {gain: 1, counts_per_gauss: 1300}}
tools: [{id: a, program: [{inclination_deg: 0, azimuth_deg: 0, toolface_deg: 0, hold_s: 1}]}]
)",
                  {"not both"});
}

TEST_F(ScenarioTest, reports_unreadable_and_non_yaml_files) {
  auto missing = load_scenario_file("/nonexistent/scenario.yaml");
  EXPECT_EQ(missing.status().code(), core::StatusCode::kIoError);
  EXPECT_NE(missing.status().message().find("/nonexistent/scenario.yaml"), std::string::npos);
  auto garbage = parse("rate_hz: [1, 2\n");
  EXPECT_EQ(garbage.status().code(), core::StatusCode::kParseError);
}

// An attitude program exercised directly: hold, ramp, spin, end behaviour.
class AttitudeProgramTest : public ::testing::Test {
 protected:
  static ToolProgram program(AtEnd at_end) {
    auto s = load_scenario_text(R"(
rate_hz: 10
tools:
  - id: t
    program:
      - {inclination_deg: 10, azimuth_deg: 350, toolface_deg: 0, hold_s: 2}
      - {inclination_deg: 20, azimuth_deg: 10, toolface_deg: 90, ramp_s: 4, hold_s: 1}
      - spin: {inclination_deg: 20, azimuth_deg: 10, toolface_from_deg: 90,
               toolface_to_deg: -270, rate_deg_s: 60}
)",
                                "program");
    EXPECT_TRUE(s.ok()) << s.status().message();
    ToolProgram p = s.value().tools[0];
    p.at_end = at_end;
    return p;
  }
};

TEST_F(AttitudeProgramTest, holds_then_ramps_the_shorter_way_then_spins) {
  const ToolProgram p = program(AtEnd::kLoop);
  // GIVEN 2 s hold + 4 s ramp + 1 s hold + 6 s spin (360 deg at 60 deg/s)
  EXPECT_DOUBLE_EQ(p.duration_s(), 13.0);
  auto at = [&](double t) { return attitude_at(p, t).value(); };
  // THEN the hold is exact
  EXPECT_DOUBLE_EQ(at(1.0).inclination_deg, 10.0);
  EXPECT_DOUBLE_EQ(at(1.0).azimuth_magnetic_deg, 350.0);
  // AND half-way through the ramp: inclination 15, azimuth 0 (350 -> 10 through north),
  // toolface 45
  EXPECT_DOUBLE_EQ(at(4.0).inclination_deg, 15.0);
  EXPECT_NEAR(at(4.0).azimuth_magnetic_deg, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(at(4.0).toolface_deg, 45.0);
  EXPECT_DOUBLE_EQ(at(6.5).toolface_deg, 90.0);
  // AND the spin turns the toolface downwards at 60 deg/s: 1.5 s after its start, 0 deg
  EXPECT_NEAR(at(8.5).toolface_deg, 0.0, 1e-9);
  EXPECT_NEAR(at(9.0).toolface_deg, 330.0, 1e-9);
  EXPECT_DOUBLE_EQ(at(9.0).inclination_deg, 20.0);
  // AND looping starts over
  EXPECT_DOUBLE_EQ(at(14.0).inclination_deg, 10.0);
  EXPECT_DOUBLE_EQ(at(14.0).azimuth_magnetic_deg, 350.0);
}

TEST_F(AttitudeProgramTest, stop_ends_and_hold_keeps_the_last_attitude) {
  EXPECT_FALSE(attitude_at(program(AtEnd::kStop), 13.0).has_value());
  EXPECT_TRUE(attitude_at(program(AtEnd::kStop), 12.9).has_value());
  auto held = attitude_at(program(AtEnd::kHold), 100.0);
  ASSERT_TRUE(held.has_value());
  EXPECT_DOUBLE_EQ(held->inclination_deg, 20.0);
  EXPECT_NEAR(held->toolface_deg, 90.0, 1e-9);  // -270 wrapped
}

TEST_F(AttitudeProgramTest, true_attitude_of_a_sequence_is_at_sequence_over_rate) {
  auto s = load_scenario_text(kMinimal, "minimal");
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(sample_time_s(*s, 6), 1.5);  // 4 Hz
  auto a = true_attitude_at(*s, "t1", 6);
  ASSERT_TRUE(a.has_value());
  EXPECT_DOUBLE_EQ(a->inclination_deg, 10.0);
  EXPECT_DOUBLE_EQ(a->azimuth_magnetic_deg, 20.0);
  EXPECT_DOUBLE_EQ(a->toolface_deg, 30.0);
  EXPECT_FALSE(true_attitude_at(*s, "nope", 0).has_value());
}

TEST_F(AttitudeProgramTest, noise_seed_depends_on_scenario_seed_and_tool_id_only) {
  auto s = load_scenario_file(std::string(MWD_SCENARIO_DIR) + "/three_tools.yaml");
  ASSERT_TRUE(s.ok());
  const auto a = errors_for_tool(*s, "tool-1").seed;
  EXPECT_NE(a, errors_for_tool(*s, "tool-2").seed);
  Scenario subset = *s;
  subset.tools.erase(subset.tools.begin());
  EXPECT_EQ(errors_for_tool(subset, "tool-1").seed, a);
  subset.seed += 1;
  EXPECT_NE(errors_for_tool(subset, "tool-1").seed, a);
}

}  // namespace
}  // namespace mwd::scenario
