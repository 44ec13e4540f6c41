#include "mwd/core/sensor_simulator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "mwd/core/angles.hpp"

namespace mwd::core {
namespace {

// An independent construction: earth-to-tool as successive rotations (azimuth about down,
// inclination about the new east axis, toolface about the tool axis).
FieldVectors rotation_model(const TrueAttitude& a, const EarthField& e) {
  using Eigen::AngleAxisd;
  const Eigen::Matrix3d tool_to_earth =
      (AngleAxisd(deg_to_rad(a.azimuth_magnetic_deg), Eigen::Vector3d::UnitZ()) *
       AngleAxisd(deg_to_rad(a.inclination_deg), Eigen::Vector3d::UnitY()) *
       AngleAxisd(deg_to_rad(a.toolface_deg), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  // At rest (vertical, azimuth and toolface 0) the tool axis points down, the high side
  // (y) north and x = y cross z west. Columns: tool x, y, z in north-east-down.
  Eigen::Matrix3d tool_axes_at_rest;
  tool_axes_at_rest.col(0) = Eigen::Vector3d{0, -1, 0};
  tool_axes_at_rest.col(1) = Eigen::Vector3d{1, 0, 0};
  tool_axes_at_rest.col(2) = Eigen::Vector3d{0, 0, 1};
  const Eigen::Matrix3d axes = tool_to_earth * tool_axes_at_rest;
  const double dip = deg_to_rad(e.dip_deg);
  const Eigen::Vector3d g{0, 0, e.gravity_g};
  const Eigen::Vector3d b{e.total_field_nT * std::cos(dip), 0, e.total_field_nT * std::sin(dip)};
  return {axes.transpose() * g, axes.transpose() * b};
}

TEST(SensorSimulatorTest, forward_model_matches_an_independent_rotation_construction) {
  const EarthField earth{48000.0, 58.0, 1.0};
  for (double inc = 0.5; inc < 180.0; inc += 7.3) {
    for (double az = 0.0; az < 360.0; az += 23.0) {
      for (double tf = 0.0; tf < 360.0; tf += 31.0) {
        const FieldVectors a = forward_model({inc, az, tf}, earth);
        const FieldVectors b = rotation_model({inc, az, tf}, earth);
        EXPECT_LT((a.gravity_g - b.gravity_g).norm(), 1e-12) << inc << " " << az << " " << tf;
        EXPECT_LT((a.field_nT - b.field_nT).norm(), 1e-8) << inc << " " << az << " " << tf;
      }
    }
  }
}

TEST(SensorSimulatorTest, forward_model_follows_the_iscwsa_gravity_convention) {
  // Gx = -G sinI sinTF, Gy = -G sinI cosTF, Gz = G cosI
  const FieldVectors v = forward_model({30.0, 10.0, 60.0}, {50000.0, 60.0, 1.0});
  EXPECT_NEAR(v.gravity_g.x(), -0.5 * std::sin(deg_to_rad(60.0)), 1e-12);
  EXPECT_NEAR(v.gravity_g.y(), -0.5 * 0.5, 1e-12);
  EXPECT_NEAR(v.gravity_g.z(), std::cos(deg_to_rad(30.0)), 1e-12);
}

TEST(SensorSimulatorTest, quantises_the_inclinometer_to_its_lsb) {
  SensorErrorModel errors;
  errors.quantize_inclinometer = true;
  SensorSimulator sim({}, errors);
  const SimulatedSample s = sim.sample({17.3, 0.0, 33.3});
  EXPECT_NEAR(std::remainder(s.inclinometer.alpha_x_deg, 0.025), 0.0, 1e-12);
  EXPECT_NEAR(std::remainder(s.inclinometer.alpha_y_deg, 0.025), 0.0, 1e-12);
  const double ax = rad_to_deg(std::asin(std::sin(deg_to_rad(17.3)) * std::sin(deg_to_rad(33.3))));
  EXPECT_NEAR(s.inclinometer.alpha_x_deg, ax, 0.0125 + 1e-12);
}

TEST(SensorSimulatorTest, magnetometer_counts_follow_the_gain_and_overflow_like_the_hmc5843) {
  SensorErrorModel errors;
  errors.quantize_magnetometer = true;
  errors.mag_counts_per_gauss = 1300.0;
  SensorSimulator sim({50000.0, 60.0, 1.0}, errors);
  const SimulatedSample s = sim.sample({0.0, 0.0, 0.0});  // vertical, north: Bz = 43301 nT
  EXPECT_DOUBLE_EQ(s.mag_counts.z(), std::round(43301.2702 * 1300.0 / 1e5));
  EXPECT_FALSE(s.mag_overflow);
  // GIVEN a gain too high for the field (6.5x the default count rate)
  errors.mag_counts_per_gauss = 8500.0;
  SensorSimulator hot({50000.0, 60.0, 1.0}, errors);
  const SimulatedSample o = hot.sample({0.0, 0.0, 0.0});
  EXPECT_TRUE(o.mag_overflow);
  EXPECT_EQ(o.mag_counts.z(), kHmc5843OverflowCount);
  EXPECT_TRUE(o.reading().sensor_status & kMagnetometerOverflow);
}

TEST(SensorSimulatorTest, applies_hard_iron_and_is_deterministic_per_seed) {
  SensorErrorModel errors;
  errors.hard_iron_nT = {1000.0, -2000.0, 500.0};
  errors.mag_noise_nT = 20.0;
  errors.seed = 7;
  SensorSimulator a({}, errors), b({}, errors);
  const FieldVectors truth = forward_model({40.0, 30.0, 20.0}, {});
  const SimulatedSample sa = a.sample({40.0, 30.0, 20.0});
  const SimulatedSample sb = b.sample({40.0, 30.0, 20.0});
  EXPECT_EQ(sa.field_nT, sb.field_nT);
  EXPECT_LT((sa.field_nT - truth.field_nT - errors.hard_iron_nT).norm(), 120.0);
}

}  // namespace
}  // namespace mwd::core
