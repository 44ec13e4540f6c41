#include "tool_simulator.hpp"

#include <cmath>
#include <cstdio>

#include "mwd/acquisition/simulator_source.hpp"

namespace mwd::bench {
namespace {

constexpr double kTemperatureC = 75.0;

core::EarthField earth() {
  core::EarthField field;
  field.total_field_nT = 48500.0;
  field.dip_deg = 65.0;
  return field;
}

core::SensorErrorModel errors_for(std::size_t index) {
  core::SensorErrorModel errors;  // tool 0: exact readings, so its frames name their samples
  if (index != 0) {
    errors.quantize_inclinometer = true;
    errors.inclinometer_noise_deg = 0.01;
    errors.quantize_magnetometer = true;
    errors.mag_noise_nT = 30.0;
    errors.seed = 1000 + index;
  }
  return errors;
}

// Away from vertical (where azimuth is undefined) and from horizontal; a golden-angle walk
// spreads azimuth and toolface.
core::TrueAttitude held_attitude(std::size_t index) {
  core::TrueAttitude attitude;
  attitude.inclination_deg = 5.0 + std::fmod(static_cast<double>(index) * 7.3, 80.0);
  attitude.azimuth_magnetic_deg = std::fmod(static_cast<double>(index) * 137.508, 360.0);
  attitude.toolface_deg = std::fmod(static_cast<double>(index) * 222.5, 360.0);
  return attitude;
}

}  // namespace

std::string tool_id_of(std::size_t index) {
  char id[32];
  std::snprintf(id, sizeof id, "lat-%03zu", index);
  return id;
}

ToolSimulator::ToolSimulator(std::size_t index)
    : index_(index),
      tool_id_(tool_id_of(index)),
      simulator_(earth(), errors_for(index)),
      attitude_(held_attitude(index)) {}

transport::RawSampleMsg ToolSimulator::sample(std::uint64_t sequence) {
  const core::TrueAttitude attitude = index_ == 0 ? frame_tool_attitude(sequence) : attitude_;
  transport::RawSampleMsg msg =
      acquisition::to_raw_sample(simulator_.sample(attitude), simulator_.errors(), kTemperatureC);
  msg.tool_id = tool_id_;
  msg.sequence = sequence;
  return msg;
}

core::TrueAttitude frame_tool_attitude(std::uint64_t sequence) {
  core::TrueAttitude attitude;
  attitude.inclination_deg = kFrameToolInclinationDeg;
  attitude.azimuth_magnetic_deg = static_cast<double>(sequence % kFrameSequenceModulus) / 10.0;
  attitude.toolface_deg = kFrameToolToolfaceDeg;
  return attitude;
}

std::optional<std::uint64_t> frame_sequence_residue(const core::LegacyFrameValues& frame) {
  if (std::abs(frame.inclination_deg - kFrameToolInclinationDeg) > 0.05 ||
      std::abs(frame.toolface_deg - kFrameToolToolfaceDeg) > 0.05) {
    return std::nullopt;
  }
  const long long tenths = std::llround(frame.azimuth_deg * 10.0);
  if (tenths < 0 || tenths >= static_cast<long long>(kFrameSequenceModulus)) return std::nullopt;
  return static_cast<std::uint64_t>(tenths);
}

}  // namespace mwd::bench
