#include "mwd/core/axis_mounting.hpp"

#include <gtest/gtest.h>

namespace mwd::core {
namespace {

TEST(AxisMountingTest, identity_by_default_and_from_text) {
  const auto parsed = AxisMounting::parse("+x,+y,+z");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  const Eigen::Vector3d v{1.0, 2.0, 3.0};
  EXPECT_EQ(parsed->to_tool(v), v);
  EXPECT_EQ(AxisMounting{}.to_tool(v), v);
  EXPECT_EQ(parsed->to_string(), "+x,+y,+z");
}

TEST(AxisMountingTest, maps_axis_order_and_signs) {
  // GIVEN a sensor rotated 90 deg about z and upside down on x
  const auto parsed = AxisMounting::parse(" -y , x , -z ");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  // WHEN a sensor vector is mapped THEN each tool axis takes its named sensor axis and sign
  EXPECT_EQ(parsed->to_tool(Eigen::Vector3d{1.0, 2.0, 3.0}), Eigen::Vector3d(-2.0, 1.0, -3.0));
  EXPECT_EQ(parsed->to_string(), "-y,+x,-z");
  EXPECT_TRUE(parsed->maps_z_to_z());
}

TEST(AxisMountingTest, maps_inclinometer_elevations_like_components) {
  const auto parsed = AxisMounting::parse("+y,-x,+z");
  ASSERT_TRUE(parsed.ok());
  const InclinometerAngles tool = parsed->to_tool(InclinometerAngles{10.0, -20.0});
  EXPECT_DOUBLE_EQ(tool.alpha_x_deg, -20.0);
  EXPECT_DOUBLE_EQ(tool.alpha_y_deg, -10.0);
}

TEST(AxisMountingTest, rejects_text_that_is_not_a_signed_permutation) {
  for (const char* bad : {"", "+x,+y", "+x,+x,+z", "+x,+y,+w", "x,y,z,x", "++x,y,z", "x;y;z"}) {
    const auto parsed = AxisMounting::parse(bad);
    EXPECT_FALSE(parsed.ok()) << bad;
    EXPECT_EQ(parsed.status().code(), StatusCode::kParseError) << bad;
  }
}

TEST(AxisMountingTest, reports_when_z_does_not_stay_the_tool_axis) {
  const auto parsed = AxisMounting::parse("+z,+y,+x");
  ASSERT_TRUE(parsed.ok());
  EXPECT_FALSE(parsed->maps_z_to_z());
}

}  // namespace
}  // namespace mwd::core
