#pragma once
// Static-survey detection: while the tool is still, a window of readings is averaged into
// one survey station. One station per still period; the detector re-arms once the tool moves.
//
// "Still": the window holds window_samples readings and every one lies within the spread
// limits of the window mean (|g - mean| and |B - mean|, vector norms). A reading outside the
// limits is movement and re-arms the detector. A non-finite reading empties the window (no
// window spans a dropout) but is not movement; so that a move hidden by a dropout is not
// missed, a still window whose mean lies outside the limits of the last reported one counts
// as a new still period too.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>

namespace mwd::core {

struct StillnessConfig {
  std::size_t window_samples = 50;      // readings that must all be still (at least 2)
  double max_gravity_spread_g = 0.002;  // max deviation of a reading from the window mean
  double max_field_spread_nT = 150.0;
};

struct StillWindow {
  std::int64_t t_first_ns = 0;
  std::int64_t t_last_ns = 0;
  std::size_t sample_count = 0;
  Eigen::Vector3d mean_gravity_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_field_nT = Eigen::Vector3d::Zero();
  double gravity_spread_g = 0.0;  // RMS of |g - mean| over the window
  double field_spread_nT = 0.0;   // RMS of |B - mean| over the window
};

class StaticSurveyDetector {
 public:
  explicit StaticSurveyDetector(StillnessConfig config = {}) : config_(config) {}

  // Returns a window once, when the tool has been still for window_samples readings.
  std::optional<StillWindow> push(std::int64_t t_sample_ns, const Eigen::Vector3d& gravity_g,
                                  const Eigen::Vector3d& field_nT);
  void reset();

 private:
  struct Entry {
    std::int64_t t_ns;
    Eigen::Vector3d gravity_g;
    Eigen::Vector3d field_nT;
  };
  StillnessConfig config_;
  std::deque<Entry> window_;
  bool reported_ = false;
  std::optional<StillWindow> last_reported_;
};

}  // namespace mwd::core
