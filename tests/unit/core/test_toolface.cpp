#include <gtest/gtest.h>

#include "attitude_test_support.hpp"
#include "mwd/core/attitude_solver.hpp"

namespace mwd::core {
namespace {

TEST(ToolfaceSelectorTest, switches_to_magnetic_below_the_switch_and_back_only_past_hysteresis) {
  ToolfaceSelector selector(2.0, 0.25);
  EXPECT_EQ(selector.select(5.0), ToolfaceKind::kGravity);
  EXPECT_EQ(selector.select(2.0), ToolfaceKind::kGravity);
  EXPECT_EQ(selector.select(1.99), ToolfaceKind::kMagnetic);
  // Noise around the switch does not flap.
  for (double inc : {2.01, 1.98, 2.2, 2.0, 2.24}) {
    EXPECT_EQ(selector.select(inc), ToolfaceKind::kMagnetic) << inc;
  }
  EXPECT_EQ(selector.select(2.26), ToolfaceKind::kGravity);
  EXPECT_EQ(selector.select(2.1), ToolfaceKind::kGravity);
}

TEST(ToolfaceSelectorTest, applies_the_chosen_kind_to_a_solution) {
  // GIVEN a stream of solutions descending through the switch then rising just above it
  const EarthField earth;
  SolverConfig config;
  ToolfaceSelector selector(config.toolface_switch_deg, 0.25);
  std::vector<ToolfaceKind> kinds;
  for (double inc : {3.0, 2.1, 1.9, 2.1, 2.3}) {
    AttitudeSolution s =
        solve_attitude(test::accelerometer_reading({inc, 50.0, 20.0}, earth), config);
    selector.apply(s);
    kinds.push_back(s.toolface_kind);
    EXPECT_NEAR(*s.toolface_deg, s.toolface_kind == ToolfaceKind::kMagnetic ? 70.0 : 20.0, 1e-7);
  }
  // THEN the stream switches once to magnetic, stays there at 2.1, returns at 2.3
  EXPECT_EQ(kinds, (std::vector<ToolfaceKind>{ToolfaceKind::kGravity, ToolfaceKind::kGravity,
                                              ToolfaceKind::kMagnetic, ToolfaceKind::kMagnetic,
                                              ToolfaceKind::kGravity}));
}

TEST(ToolfaceSelectorTest, leaves_a_solution_without_inclination_alone) {
  ToolfaceSelector selector;
  AttitudeSolution s;
  selector.apply(s);
  EXPECT_FALSE(s.toolface_deg);
}

}  // namespace
}  // namespace mwd::core
