#pragma once
// A simulated rig depth that follows a tool's attitude program: the bit drills ahead at a
// constant rate of penetration while the attitude changes (ramps and spins: the tool is
// drilling) and stays where it is while the attitude holds (a connection: the pumps are off
// and the tool takes its static survey). So every survey station of the simulated tool has a
// depth, and depth grows between stations as on a rig.
//
// What can fail: check_profile() refuses (kInvalidArgument) a start depth or rate that is not a
// finite number >= 0.

#include "mwd/core/status.hpp"
#include "mwd/scenario/scenario.hpp"

namespace mwd::depth {

struct DrillingProfile {
  double start_depth_m = 1000.0;  // bit depth at the program's start
  double rop_m_per_h = 30.0;      // rate of penetration while drilling
};

core::Status check_profile(const DrillingProfile& profile);

// The bit depth t_s seconds after the program's start (a looping program drills on each
// cycle; a stopped or held program keeps its last depth).
double bit_depth_at(const scenario::ToolProgram& program, double t_s,
                    const DrillingProfile& profile);

}  // namespace mwd::depth
