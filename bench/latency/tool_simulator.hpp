#pragma once
// The raw samples the latency tool publishes, made the way mwd-acquisition makes them
// (core::SensorSimulator, then acquisition::to_raw_sample), so the solver does its real work.
//
// Tool 0 is the one the gateway puts on the serial line. It is noise-free and unquantised,
// holds inclination 30 deg and gravity toolface 45 deg, and steps its magnetic azimuth by
// 0.1 deg per sample: (sequence mod 3600) / 10. The frame's azimuth (tenths of a degree) thus
// names the sequence of the sample it came from, modulo 3600 (36 s at 100 Hz). The other tools
// hold attitudes spread over inclination, azimuth and toolface, with the ADIS16209 and HMC5843
// quantisation and noise of deploy/scenarios/three_tools.yaml.
//
// Nothing here fails.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::bench {

inline constexpr double kFrameToolInclinationDeg = 30.0;
inline constexpr double kFrameToolToolfaceDeg = 45.0;
inline constexpr std::uint64_t kFrameSequenceModulus = 3600;

// "lat-000", "lat-001", ...
std::string tool_id_of(std::size_t index);

class ToolSimulator {
 public:
  explicit ToolSimulator(std::size_t index);

  // The sample of this sequence, t_sample_ns left 0 (the publisher stamps it when it writes).
  transport::RawSampleMsg sample(std::uint64_t sequence);
  const std::string& tool_id() const { return tool_id_; }

 private:
  std::size_t index_;
  std::string tool_id_;
  core::SensorSimulator simulator_;
  core::TrueAttitude attitude_;  // the held attitude (tools other than 0)
};

// The true attitude of tool 0's sample `sequence`.
core::TrueAttitude frame_tool_attitude(std::uint64_t sequence);

// The sequence residue (mod kFrameSequenceModulus) a frame of tool 0 carries; nothing when the
// frame does not look like tool 0's (inclination or toolface off by more than 0.05 deg).
std::optional<std::uint64_t> frame_sequence_residue(const core::LegacyFrameValues& frame);

}  // namespace mwd::bench
