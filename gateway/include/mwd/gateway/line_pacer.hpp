#pragma once
// Paces frames to the line: at most one frame per interval, the interval being the time a
// frame takes on the wire (or a slower configured one). Time is passed in, so the logic runs
// on a fake clock in tests. A late frame does not earn a burst: the next one waits a whole
// interval from when the late one went out.

#include <chrono>

#include "mwd/serial/serial_config.hpp"

namespace mwd::gateway {

class LinePacer {
 public:
  explicit LinePacer(std::chrono::nanoseconds interval) : interval_(interval) {}

  // How long to wait at `now` before the next frame may start; zero when it may start.
  std::chrono::nanoseconds wait_at(std::chrono::nanoseconds now) const {
    if (!has_sent_) return std::chrono::nanoseconds{0};
    const std::chrono::nanoseconds next = last_sent_ + interval_;
    return next > now ? next - now : std::chrono::nanoseconds{0};
  }
  // Records that a frame started at `now`.
  void sent_at(std::chrono::nanoseconds now) {
    last_sent_ = now;
    has_sent_ = true;
  }
  std::chrono::nanoseconds interval() const { return interval_; }

 private:
  std::chrono::nanoseconds interval_;
  std::chrono::nanoseconds last_sent_{0};
  bool has_sent_ = false;
};

// The frame interval of a line: the time 7 bytes take at its baud and framing, or
// min_interval when that is longer.
std::chrono::nanoseconds frame_interval(const serial::SerialPortConfig& line,
                                        std::chrono::milliseconds min_interval);

}  // namespace mwd::gateway
