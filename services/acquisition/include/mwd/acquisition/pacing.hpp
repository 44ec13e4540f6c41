#pragma once
// Steady pacing with absolute deadlines: tick k is due at start + k * period, so waiting
// never accumulates drift. A tick that comes late but within one period runs at once; when
// more than a whole period was lost, the missed ticks are skipped (counted), never burst.

#include <cstdint>

namespace mwd::acquisition {

class PacingClock {
 public:
  virtual ~PacingClock() = default;
  virtual std::int64_t now_ns() = 0;  // monotonic
  virtual void sleep_until_ns(std::int64_t deadline_ns) = 0;
  virtual std::int64_t wall_ns() = 0;  // for message time stamps
};

// std::chrono::steady_clock / system_clock.
class SteadyPacingClock final : public PacingClock {
 public:
  std::int64_t now_ns() override;
  void sleep_until_ns(std::int64_t deadline_ns) override;
  std::int64_t wall_ns() override;
};

class Pacer {
 public:
  struct Tick {
    std::uint64_t index = 0;  // k: due at start + k * period
    std::int64_t deadline_ns = 0;
    std::uint64_t skipped = 0;  // ticks given up since the previous one
  };

  // period_ns > 0.
  Pacer(std::int64_t start_ns, std::int64_t period_ns);

  // The first tick: index 0, due at start.
  Tick first() const { return {0, start_ns_, 0}; }
  // The tick after `previous`, given the time now (after previous's work was done).
  Tick next(const Tick& previous, std::int64_t now_ns) const;

  std::int64_t deadline_of(std::uint64_t index) const {
    return start_ns_ + static_cast<std::int64_t>(index) * period_ns_;
  }
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t start_ns_;
  std::int64_t period_ns_;
};

}  // namespace mwd::acquisition
