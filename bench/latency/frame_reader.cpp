#include "frame_reader.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <vector>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/runtime/clock.hpp"
#include "tool_simulator.hpp"

namespace mwd::bench {

void FrameReader::run() {
  mwd::core::LegacyFrameDecoder decoder(mwd::core::kDefaultLegacyHeader);
  std::vector<mwd::core::LegacyFrameValues> frames;
  std::uint8_t buffer[512];
  while (!stop_.load()) {
    pollfd ready{fd_, POLLIN, 0};
    if (::poll(&ready, 1, 50) <= 0) continue;
    if ((ready.revents & POLLIN) == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));  // hang-up: nobody open yet
      continue;
    }
    const ssize_t got = ::read(fd_, buffer, sizeof buffer);
    const std::int64_t t_read = mwd::runtime::wall_clock_ns();
    if (got <= 0) {
      if (got < 0 && errno != EINTR && errno != EAGAIN) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      continue;
    }
    frames.clear();
    decoder.push(buffer, static_cast<std::size_t>(got), frames);
    for (const auto& frame : frames) {
      if (const auto residue = mwd::bench::frame_sequence_residue(frame)) {
        timeline_.frame_read(*residue, t_read);
      } else {
        timeline_.frame_unmatched();
      }
    }
  }
}

}  // namespace mwd::bench
