// The simulated rig depth follows the tool's program: it grows at the rate of penetration
// while the attitude ramps or spins and stands still while it holds (survey time).
#include "mwd/depth/drilling_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mwd::depth {
namespace {

scenario::ToolProgram program(scenario::AtEnd at_end) {
  scenario::ToolProgram p;
  p.tool_id = "tool-1";
  p.at_end = at_end;
  scenario::AttitudeSegment still;
  still.inclination_deg = 30;
  still.hold_s = 100;  // 0..100 s: still
  scenario::AttitudeSegment build;
  build.inclination_deg = 40;
  build.ramp_s = 360;  // 100..460 s: drilling
  build.hold_s = 40;   // 460..500 s: still
  scenario::AttitudeSegment spin;
  spin.kind = scenario::AttitudeSegment::Kind::kSpin;
  spin.inclination_deg = 40;
  spin.toolface_deg = 0;
  spin.toolface_to_deg = 360;
  spin.rate_deg_s = 1;  // 500..860 s: rotating, drilling
  p.segments = {still, build, spin};
  return p;
}

class DrillingProfileTest : public ::testing::Test {
 protected:
  DrillingProfile profile_{1000.0, 36.0};  // 36 m/h = 1 cm/s
};

TEST_F(DrillingProfileTest, depth_stands_still_while_the_attitude_holds) {
  const auto p = program(scenario::AtEnd::kStop);
  EXPECT_DOUBLE_EQ(bit_depth_at(p, 0, profile_), 1000.0);
  EXPECT_DOUBLE_EQ(bit_depth_at(p, 99, profile_), 1000.0);
  EXPECT_DOUBLE_EQ(bit_depth_at(p, 460, profile_), 1003.6);
  EXPECT_DOUBLE_EQ(bit_depth_at(p, 480, profile_), 1003.6);
}

TEST_F(DrillingProfileTest, depth_grows_at_the_rate_of_penetration_while_drilling) {
  const auto p = program(scenario::AtEnd::kStop);
  EXPECT_NEAR(bit_depth_at(p, 280, profile_), 1001.8, 1e-9);  // half the build
  EXPECT_NEAR(bit_depth_at(p, 680, profile_), 1005.4, 1e-9);  // half the spin
  EXPECT_NEAR(bit_depth_at(p, 860, profile_), 1007.2, 1e-9);
  EXPECT_NEAR(bit_depth_at(p, 5000, profile_), 1007.2, 1e-9);  // stopped: stays
}

TEST_F(DrillingProfileTest, a_looping_program_drills_on_every_cycle) {
  const auto p = program(scenario::AtEnd::kLoop);
  EXPECT_NEAR(bit_depth_at(p, 860 + 50, profile_), 1007.2, 1e-9);  // the next cycle's hold
  EXPECT_NEAR(bit_depth_at(p, 2 * 860 + 280, profile_), 1000.0 + 2 * 7.2 + 1.8, 1e-9);
}

TEST_F(DrillingProfileTest, refuses_a_negative_or_undefined_profile) {
  EXPECT_FALSE(check_profile({-1.0, 30.0}).ok());
  EXPECT_FALSE(check_profile({1000.0, std::nan("")}).ok());
  EXPECT_TRUE(check_profile({0.0, 0.0}).ok());
}

}  // namespace
}  // namespace mwd::depth
