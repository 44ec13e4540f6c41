#include "coverage.hpp"

#include <algorithm>
#include <array>

#include "mwd/core/mag_calibration.hpp"

namespace mwd::calibrate {
namespace {

struct Sector {
  Eigen::Vector3d direction;
  std::string label;
  int axes = 0;  // how many axes the direction uses: faces (1), edges (2), corners (3)
};

const std::vector<Sector>& sectors() {
  static const std::vector<Sector> all = [] {
    std::vector<Sector> out;
    const char* axis_names[3] = {"X", "Y", "Z"};
    for (int i = -1; i <= 1; ++i) {
      for (int j = -1; j <= 1; ++j) {
        for (int k = -1; k <= 1; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          Sector s;
          s.direction = Eigen::Vector3d(i, j, k).normalized();
          const int signs[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            if (signs[a] == 0) continue;
            s.label += signs[a] > 0 ? "+" : "-";
            s.label += axis_names[a];
            ++s.axes;
          }
          out.push_back(std::move(s));
        }
      }
    }
    return out;
  }();
  return all;
}

constexpr std::size_t kMinSamplesForFittedCentre = 30;

}  // namespace

const std::vector<std::string>& sector_labels() {
  static const std::vector<std::string> labels = [] {
    std::vector<std::string> out;
    for (const auto& s : sectors()) out.push_back(s.label);
    return out;
  }();
  return labels;
}

Eigen::Vector3d estimate_centre(const std::vector<Eigen::Vector3d>& samples) {
  if (samples.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d low = samples.front();
  Eigen::Vector3d high = samples.front();
  for (const auto& s : samples) {
    low = low.cwiseMin(s);
    high = high.cwiseMax(s);
  }
  const Eigen::Vector3d midpoint = 0.5 * (low + high);
  if (samples.size() < kMinSamplesForFittedCentre) return midpoint;
  core::EllipsoidFitOptions options;
  options.min_samples = 0;
  options.min_coverage = 0.0;
  const auto fit = core::fit_ellipsoid(samples, options);
  if (!fit.ok()) return midpoint;
  const Eigen::Vector3d centre = fit->calibration.offset_counts;
  // A fit on a small cap of the sphere may put its centre anywhere; inside the box it helps.
  if ((centre.array() < low.array()).any() || (centre.array() > high.array()).any()) {
    return midpoint;
  }
  return centre;
}

CoverageView coverage_view(const std::vector<Eigen::Vector3d>& samples,
                           const Eigen::Vector3d& centre_counts) {
  const auto& all = sectors();
  std::array<bool, kSectorCount> hit{};
  for (const auto& sample : samples) {
    const Eigen::Vector3d d = sample - centre_counts;
    if (!d.allFinite() || d.squaredNorm() == 0.0) continue;
    std::size_t best = 0;
    double best_dot = -2.0;
    for (std::size_t s = 0; s < all.size(); ++s) {
      const double dot = all[s].direction.dot(d);
      if (dot > best_dot) {
        best_dot = dot;
        best = s;
      }
    }
    hit[best] = true;
  }
  CoverageView view;
  view.centre_counts = centre_counts;
  view.sectors_covered = static_cast<std::size_t>(std::count(hit.begin(), hit.end(), true));
  view.coverage = static_cast<double>(view.sectors_covered) / static_cast<double>(kSectorCount);
  for (int axes = 1; axes <= 3; ++axes) {
    for (std::size_t s = 0; s < all.size(); ++s) {
      if (!hit[s] && all[s].axes == axes) view.missing.push_back(all[s].label);
    }
  }
  return view;
}

}  // namespace mwd::calibrate
