#include "mwd/depth/drilling_profile.hpp"

#include <algorithm>
#include <cmath>

namespace mwd::depth {
namespace {

// Seconds of drilling (ramps and spins) in the first t_s seconds of one pass of the program.
double drilling_seconds(const scenario::ToolProgram& program, double t_s) {
  double drilled = 0.0;
  double start = 0.0;
  for (const scenario::AttitudeSegment& segment : program.segments) {
    if (t_s <= start) break;
    const double into = t_s - start;
    // A hold segment: ramp (drilling), then hold (still). A spin: ramp, then spin (drilling).
    const double ramp = std::min(into, segment.ramp_s);
    drilled += ramp;
    if (segment.kind == scenario::AttitudeSegment::Kind::kSpin) {
      drilled += std::clamp(into - segment.ramp_s, 0.0, segment.spin_s());
    }
    start += segment.duration_s();
  }
  return drilled;
}

}  // namespace

core::Status check_profile(const DrillingProfile& profile) {
  if (!std::isfinite(profile.start_depth_m) || profile.start_depth_m < 0.0) {
    return {core::StatusCode::kInvalidArgument, "start depth must be a finite number >= 0 m"};
  }
  if (!std::isfinite(profile.rop_m_per_h) || profile.rop_m_per_h < 0.0) {
    return {core::StatusCode::kInvalidArgument,
            "rate of penetration must be a finite number >= 0 m/h"};
  }
  return {};
}

double bit_depth_at(const scenario::ToolProgram& program, double t_s,
                    const DrillingProfile& profile) {
  const double cycle = program.duration_s();
  const double t = std::max(t_s, 0.0);
  double drilled_s = 0.0;
  if (cycle <= 0.0) {
    drilled_s = 0.0;
  } else if (program.at_end == scenario::AtEnd::kLoop) {
    const double cycles = std::floor(t / cycle);
    drilled_s =
        cycles * drilling_seconds(program, cycle) + drilling_seconds(program, t - cycles * cycle);
  } else {
    drilled_s = drilling_seconds(program, std::min(t, cycle));
  }
  return profile.start_depth_m + profile.rop_m_per_h * drilled_s / 3600.0;
}

}  // namespace mwd::depth
