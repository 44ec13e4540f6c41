#include "mwd/core/angles.hpp"

#include <gtest/gtest.h>

namespace mwd::core {
namespace {

TEST(AnglesTest, wraps_into_zero_to_360) {
  EXPECT_DOUBLE_EQ(wrap_360_deg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_360_deg(360.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_360_deg(-0.0), 0.0);
  EXPECT_FALSE(std::signbit(wrap_360_deg(-0.0)));
  EXPECT_DOUBLE_EQ(wrap_360_deg(-1.0), 359.0);
  EXPECT_DOUBLE_EQ(wrap_360_deg(721.5), 1.5);
  EXPECT_LT(wrap_360_deg(-1e-20), 360.0);  // rounds to 360 in double: must come back as 0
}

TEST(AnglesTest, difference_takes_the_short_way_round) {
  EXPECT_DOUBLE_EQ(angle_difference_deg(1.0, 359.0), 2.0);
  EXPECT_DOUBLE_EQ(angle_difference_deg(359.0, 1.0), -2.0);
  EXPECT_DOUBLE_EQ(angle_difference_deg(180.0, 0.0), 180.0);
  EXPECT_DOUBLE_EQ(angle_difference_deg(10.0, 10.0), 0.0);
}

}  // namespace
}  // namespace mwd::core
