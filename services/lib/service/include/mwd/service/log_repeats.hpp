#pragma once
// A run of one repeated log line collapsed into its first line and a count. Fast DDS repeats
// some warnings hundreds of times a second (a DDS Security handshake logs "No key material
// yet" for every message that comes before the keys), and a peer's bad packets can repeat
// one just as fast: the count keeps what happened without flooding the service's log.

#include <chrono>
#include <cstdint>
#include <string>

namespace mwd::service {

class LogRepeats {
 public:
  using Clock = std::chrono::steady_clock;

  // A line repeated within `window` of the first of its run is counted, not printed; one
  // repeated for longer is printed again once per window, with the count so far.
  explicit LogRepeats(Clock::duration window) : window_(window) {}

  struct Outcome {
    bool print = false;                 // print this line
    std::uint64_t earlier_repeats = 0;  // first report: the line before came this many more times
  };
  Outcome on_line(const std::string& line, Clock::time_point now);

  // The repeats of the last line counted and not reported yet (the caller reports them at a
  // flush); zero after.
  std::uint64_t take_repeats();

 private:
  Clock::duration window_;
  std::string last_line_;
  Clock::time_point run_start_{};
  bool any_ = false;
  std::uint64_t repeats_ = 0;
};

}  // namespace mwd::service
