#include "mwd/gateway/line_pacer.hpp"

#include <algorithm>

#include "mwd/core/legacy_frame.hpp"

namespace mwd::gateway {

std::chrono::nanoseconds frame_interval(const serial::SerialPortConfig& line,
                                        std::chrono::milliseconds min_interval) {
  return std::max<std::chrono::nanoseconds>(serial::transmission_time(line, core::kLegacyFrameSize),
                                            min_interval);
}

}  // namespace mwd::gateway
