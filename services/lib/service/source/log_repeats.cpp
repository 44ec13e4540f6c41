#include "mwd/service/log_repeats.hpp"

namespace mwd::service {

LogRepeats::Outcome LogRepeats::on_line(const std::string& line, Clock::time_point now) {
  if (any_ && line == last_line_ && now - run_start_ < window_) {
    ++repeats_;
    return {};
  }
  Outcome outcome;
  outcome.print = true;
  outcome.earlier_repeats = take_repeats();
  if (line != last_line_) last_line_ = line;
  run_start_ = now;
  any_ = true;
  return outcome;
}

std::uint64_t LogRepeats::take_repeats() {
  const std::uint64_t repeats = repeats_;
  repeats_ = 0;
  return repeats;
}

}  // namespace mwd::service
