#pragma once
// SVG drawings of a trajectory: the plan view (east across, north up) and the vertical section
// (section distance across, TVD down), both at equal scale on the two axes, with a grid, labelled
// axes, the path as a line and one marker (`<circle class="station">`, titled with its MD) per
// station. Pure text generation; writing files is the caller's.

#include <optional>
#include <string>
#include <vector>

#include "mwd/core/survey/trajectory.hpp"

namespace mwd::survey {

struct PlotInput {
  std::vector<core::survey::TrajectoryPoint> points;  // the accepted stations, in MD order
  std::optional<core::survey::TieOn> tie_on;          // drawn as its own marker when set
  std::string unit = "m";
  std::string north_name = "true";
  double vs_azimuth_deg = 0.0;
  double origin_north = 0.0;  // the vertical section's origin, as in TrajectoryOptions
  double origin_east = 0.0;
  std::string title;
};

std::string plan_view_svg(const PlotInput& input);
std::string vertical_section_svg(const PlotInput& input);

}  // namespace mwd::survey
