#include "mwd/acquisition/pacing.hpp"

#include <chrono>
#include <thread>

namespace mwd::acquisition {

std::int64_t SteadyPacingClock::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyPacingClock::sleep_until_ns(std::int64_t deadline_ns) {
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::nanoseconds(deadline_ns)));
}

std::int64_t SteadyPacingClock::wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

Pacer::Pacer(std::int64_t start_ns, std::int64_t period_ns)
    : start_ns_(start_ns), period_ns_(period_ns > 0 ? period_ns : 1) {}

Pacer::Tick Pacer::next(const Tick& previous, std::int64_t now_ns) const {
  Tick tick{previous.index + 1, deadline_of(previous.index + 1), 0};
  // Late by a whole period or more: resume at the latest deadline already passed.
  if (now_ns >= tick.deadline_ns + period_ns_) {
    const auto latest = static_cast<std::uint64_t>((now_ns - start_ns_) / period_ns_);
    tick.skipped = latest - tick.index;
    tick.index = latest;
    tick.deadline_ns = deadline_of(latest);
  }
  return tick;
}

}  // namespace mwd::acquisition
