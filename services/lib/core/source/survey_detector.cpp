#include "mwd/core/survey_detector.hpp"

#include <algorithm>
#include <cmath>

#include "mwd/core/angles.hpp"
#include "mwd/core/survey_station.hpp"

namespace mwd::core {
namespace {

// One reading is trivially still; a window must be able to show movement.
constexpr std::size_t kMinWindowSamples = 2;
constexpr double kMaxSpreadDeg = 180.0;

// A spread in radians (possibly infinite) as a capped angle in degrees.
double spread_deg(double spread_rad) {
  if (!(spread_rad < kPi)) return kMaxSpreadDeg;  // also NaN: no better estimate than "any"
  return std::min(rad_to_deg(spread_rad), kMaxSpreadDeg);
}

}  // namespace

std::optional<StillWindow> StaticSurveyDetector::push(std::int64_t t_sample_ns,
                                                      const Eigen::Vector3d& gravity_g,
                                                      const Eigen::Vector3d& field_nT) {
  if (!gravity_g.allFinite() || !field_nT.allFinite()) {
    window_.clear();
    return std::nullopt;
  }
  const std::size_t size = std::max(config_.window_samples, kMinWindowSamples);
  window_.push_back({t_sample_ns, gravity_g, field_nT});
  while (window_.size() > size) window_.pop_front();
  if (window_.size() < size) return std::nullopt;

  Eigen::Vector3d mean_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_b = Eigen::Vector3d::Zero();
  for (const auto& e : window_) {
    mean_g += e.gravity_g;
    mean_b += e.field_nT;
  }
  const auto n = static_cast<double>(window_.size());
  mean_g /= n;
  mean_b /= n;

  double sum_sq_g = 0.0;
  double sum_sq_b = 0.0;
  for (const auto& e : window_) {
    const double dg = (e.gravity_g - mean_g).norm();
    const double db = (e.field_nT - mean_b).norm();
    if (dg > config_.max_gravity_spread_g || db > config_.max_field_spread_nT) {
      reported_ = false;  // moving: the next still window is a new station
      return std::nullopt;
    }
    sum_sq_g += dg * dg;
    sum_sq_b += db * db;
  }

  // Still. A dropout may have hidden a move; a mean away from the last station's reveals it.
  if (reported_ && last_reported_ &&
      ((mean_g - last_reported_->mean_gravity_g).norm() > config_.max_gravity_spread_g ||
       (mean_b - last_reported_->mean_field_nT).norm() > config_.max_field_spread_nT)) {
    reported_ = false;
  }
  if (reported_) return std::nullopt;

  StillWindow window;
  window.t_first_ns = window_.front().t_ns;
  window.t_last_ns = window_.back().t_ns;
  window.sample_count = window_.size();
  window.mean_gravity_g = mean_g;
  window.mean_field_nT = mean_b;
  window.gravity_spread_g = std::sqrt(sum_sq_g / n);
  window.field_spread_nT = std::sqrt(sum_sq_b / n);
  reported_ = true;
  last_reported_ = window;
  return window;
}

void StaticSurveyDetector::reset() {
  window_.clear();
  reported_ = false;
  last_reported_.reset();
}

SurveyStation make_survey_station(const StillWindow& window, const SolverConfig& config) {
  SensorReading reading;
  reading.gravity_g = window.mean_gravity_g;
  reading.field_nT = window.mean_field_nT;

  SurveyStation station;
  station.attitude = solve_attitude(reading, config);
  station.t_first_ns = window.t_first_ns;
  station.t_last_ns = window.t_last_ns;
  station.sample_count = window.sample_count;
  station.gravity_spread_g = window.gravity_spread_g;
  station.field_spread_nT = window.field_spread_nT;

  const Eigen::Vector3d& g = window.mean_gravity_g;
  const Eigen::Vector3d& b = window.mean_field_nT;
  const double g_norm = g.norm();
  const double tilt_rad = window.gravity_spread_g / g_norm;  // inf when |G| = 0
  const double sin_inc = std::hypot(g.x(), g.y()) / g_norm;

  if (station.attitude.inclination_deg) station.inclination_spread_deg = spread_deg(tilt_rad);
  if (station.attitude.azimuth_magnetic_deg) {
    const Eigen::Vector3d down = g / g_norm;
    const double b_v = b.dot(down);
    const double b_h = (b - b_v * down).norm();
    const double field_term = window.field_spread_nT / b_h;
    const double tilt_term =
        tilt_rad * std::sqrt(1.0 / (sin_inc * sin_inc) + (b_v / b_h) * (b_v / b_h));
    station.azimuth_spread_deg = spread_deg(std::hypot(field_term, tilt_term));
  }
  if (station.attitude.toolface_deg) {
    station.toolface_spread_deg =
        station.attitude.toolface_kind == ToolfaceKind::kGravity
            ? spread_deg(tilt_rad / sin_inc)
            : spread_deg(window.field_spread_nT / std::hypot(b.x(), b.y()));
  }
  return station;
}

}  // namespace mwd::core
