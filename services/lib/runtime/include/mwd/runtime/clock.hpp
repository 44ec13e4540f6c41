#pragma once
// The base library's clocks (mwd/base/clock.hpp), under the names the services use.

#include "mwd/base/clock.hpp"

namespace mwd::runtime {

using base::monotonic_ns;
using base::wall_clock_ns;

}  // namespace mwd::runtime
