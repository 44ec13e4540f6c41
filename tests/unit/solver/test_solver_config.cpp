// The solver's YAML config: good files parse, every kind of bad one is refused by name.
#include <gtest/gtest.h>

#include "mwd/runtime/yaml_config.hpp"
#include "mwd/solver/solver_config.hpp"

namespace {

using mwd::solver::SolverServiceConfig;

mwd::core::Status parse(const std::string& text, SolverServiceConfig& config) {
  auto root = mwd::runtime::parse_yaml_text(text, "test.yaml");
  if (!root.ok()) return root.status();
  return mwd::solver::read_solver_config(*root, config, "", "test.yaml");
}

TEST(SolverConfigTest, reads_every_section) {
  SolverServiceConfig config;
  const auto status = parse(R"(
log_level: debug
bus: {domain_id: 3}
solver: {model: paper, hemisphere: from-dip, toolface_switch_deg: 3.0, tools: [a, b]}
reference: {total_field_nT: 48000, dip_deg: 58, declination_deg: 2.5, grid_convergence_deg: -0.5}
qc: {total_field_tolerance_nT: 250, dip_tolerance_deg: 0.3}
mounting: {magnetometer: "-y,+x,+z"}
survey: {enabled: false, window_samples: 20}
)",
                            config);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(config.solver.model, mwd::core::AttitudeModel::kPaper);
  EXPECT_EQ(config.solver.hemisphere, mwd::core::Hemisphere::kFromDip);
  EXPECT_DOUBLE_EQ(config.solver.toolface_switch_deg, 3.0);
  EXPECT_EQ(config.tools, (std::set<std::string>{"a", "b"}));
  EXPECT_DOUBLE_EQ(*config.solver.reference.total_field_nT, 48000.0);
  EXPECT_DOUBLE_EQ(config.solver.reference.declination_deg, 2.5);
  EXPECT_DOUBLE_EQ(config.solver.limits.dip_tolerance_deg, 0.3);
  EXPECT_EQ(config.mounting.magnetometer.to_string(), "-y,+x,+z");
  EXPECT_FALSE(config.survey_enabled);
  EXPECT_EQ(config.stillness.window_samples, 20u);
}

TEST(SolverConfigTest, reads_the_tool_idle_timeout_and_refuses_one_out_of_range) {
  SolverServiceConfig config;
  EXPECT_EQ(config.tool_idle_timeout, std::chrono::minutes(10));  // the documented default
  ASSERT_TRUE(parse("solver: {tool_idle_timeout_s: 0.25}\n", config).ok());
  EXPECT_EQ(config.tool_idle_timeout, std::chrono::milliseconds(250));
  for (const std::string bad : {"0", "-1", "86401", ".nan"}) {
    SolverServiceConfig refused;
    const auto status = parse("solver: {tool_idle_timeout_s: " + bad + "}\n", refused);
    EXPECT_FALSE(status.ok()) << bad;
    EXPECT_NE(status.message().find("tool_idle_timeout_s"), std::string::npos) << status.message();
  }
}

TEST(SolverConfigTest, rejects_unknown_key_naming_it) {
  SolverServiceConfig config;
  const auto status = parse("solver: {modle: exact}\n", config);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("modle"), std::string::npos) << status.message();
}

TEST(SolverConfigTest, rejects_unknown_model) {
  SolverServiceConfig config;
  const auto status = parse("solver: {model: magic}\n", config);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("magic"), std::string::npos) << status.message();
}

TEST(SolverConfigTest, rejects_wrong_type_with_line) {
  SolverServiceConfig config;
  const auto status = parse("reference:\n  dip_deg: steep\n", config);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("dip_deg"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("line 2"), std::string::npos) << status.message();
}

TEST(SolverConfigTest, rejects_hemisphere_from_dip_without_reference_dip) {
  SolverServiceConfig config;
  EXPECT_FALSE(parse("solver: {hemisphere: from-dip}\n", config).ok());
}

TEST(SolverConfigTest, rejects_inclinometer_mounting_that_moves_the_tool_axis) {
  SolverServiceConfig config;
  EXPECT_FALSE(parse("mounting: {inclinometer: \"+z,+y,+x\"}\n", config).ok());
}

TEST(SolverConfigTest, rejects_missing_calibration_file) {
  SolverServiceConfig config;
  const auto status = parse("calibrations: {tool-1: /nonexistent/cal.json}\n", config);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("tool-1"), std::string::npos) << status.message();
}

}  // namespace
