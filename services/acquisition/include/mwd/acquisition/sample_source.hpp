#pragma once
// Where the samples of one tool come from: the sensors (HardwareSource) or a simulated tool
// (SimulatorSource). The service asks each source once per tick.

#include <cstdint>
#include <optional>
#include <string>

#include "mwd/core/status.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::acquisition {

class SampleSource {
 public:
  virtual ~SampleSource() = default;

  virtual const std::string& tool_id() const = 0;

  // The sample numbered `sequence` (0, 1, 2, ... without gaps) for the tick whose deadline
  // was tick_wall_ns (wall clock). Returns a RawSampleMsg ready to publish; nullopt once the
  // source has ended (a scenario program that stops). Fails (kIoError) when the sensors could
  // not be read: the service counts and logs it, and asks again at the next tick with the
  // same sequence number.
  virtual core::Result<std::optional<transport::RawSampleMsg>> read(std::uint64_t sequence,
                                                                    std::int64_t tick_wall_ns) = 0;

  // Source-specific counters for the health report ("stale=3"), empty when none.
  virtual std::string detail() const { return {}; }
};

}  // namespace mwd::acquisition
