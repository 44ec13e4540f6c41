#pragma once
// Live coverage of orientations while the operator turns the tool: which of the 26 sectors
// (core::orientation_coverage's directions of a 3x3x3 cube but its centre) already hold a
// sample, and which do not, named by sensor axes ("+X", "-Y+Z", "+X-Y-Z") so the operator
// knows where to point the tool next. Nothing here fails.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace mwd::calibrate {

inline constexpr std::size_t kSectorCount = 26;

struct CoverageView {
  Eigen::Vector3d centre_counts = Eigen::Vector3d::Zero();
  std::size_t sectors_covered = 0;
  double coverage = 0.0;             // sectors_covered / 26, as core::orientation_coverage
  std::vector<std::string> missing;  // labels of the empty sectors, faces first
};

// The sector labels in core's order (i, j, k over -1..1, the centre left out).
const std::vector<std::string>& sector_labels();

// The centre to measure coverage from: the ellipsoid fit's centre once the samples give one
// that lies inside their bounding box, else the midpoint of each axis' range.
Eigen::Vector3d estimate_centre(const std::vector<Eigen::Vector3d>& samples);

CoverageView coverage_view(const std::vector<Eigen::Vector3d>& samples,
                           const Eigen::Vector3d& centre_counts);
inline CoverageView coverage_view(const std::vector<Eigen::Vector3d>& samples) {
  return coverage_view(samples, estimate_centre(samples));
}

}  // namespace mwd::calibrate
