#include "mwd/can/sample_conversion.hpp"

#include <cmath>
#include <limits>

namespace mwd::can {
namespace {

core::Status invalid(const transport::RawSampleMsg& m, const std::string& what) {
  return {
      core::StatusCode::kInvalidArgument,
      "tool " + m.tool_id + " sample " + std::to_string(m.sequence) + " cannot go on CAN: " + what};
}

}  // namespace

core::Result<can::CanSample> to_can_sample(const transport::RawSampleMsg& message,
                                           std::uint8_t node_id) {
  if (message.gravity_sensor != transport::GravitySensor::kInclinometer) {
    return invalid(message, "the CAN layout carries inclinometer angles, not an accelerometer");
  }
  can::CanSample sample;
  sample.node_id = node_id;
  sample.sequence = message.sequence;
  sample.alpha_x_deg = message.alpha_x_deg;
  sample.alpha_y_deg = message.alpha_y_deg;
  constexpr std::uint32_t kMax16 = std::numeric_limits<std::uint16_t>::max();
  if (message.inclinometer_status > kMax16 || message.magnetometer_status > kMax16) {
    return invalid(message, "status bits above 16 bits");
  }
  sample.inclinometer_status = static_cast<std::uint16_t>(message.inclinometer_status);
  sample.magnetometer_status = static_cast<std::uint16_t>(message.magnetometer_status);
  for (std::size_t i = 0; i < 3; ++i) {
    const double c = message.mag_counts[i];
    // The frames carry the sensor's resolution (1 count), as they round angles to 0.025 deg.
    const double rounded = std::isfinite(c) ? std::round(c) : c;
    if (!std::isfinite(rounded) || rounded < std::numeric_limits<std::int16_t>::min() ||
        rounded > std::numeric_limits<std::int16_t>::max()) {
      return invalid(message, "magnetometer count " + std::to_string(c) + " is outside int16");
    }
    sample.mag_counts[i] = static_cast<std::int32_t>(rounded);
  }
  bool gain_found = false;
  for (std::size_t code = 0; code < kCountsPerGaussByGainCode.size(); ++code) {
    if (kCountsPerGaussByGainCode[code] == message.mag_counts_per_gauss) {
      sample.gain_code = static_cast<std::uint8_t>(code);
      gain_found = true;
    }
  }
  if (!gain_found) {
    return invalid(message, "gain " + std::to_string(message.mag_counts_per_gauss) +
                                " counts/gauss is not an HMC5843 gain");
  }
  if (std::isfinite(message.temperature_c)) sample.temperature_c = message.temperature_c;
  // Refusals of the frame layout itself (angle range, temperature range, node id).
  if (auto frames = can::encode_sample(sample); !frames.ok()) {
    return invalid(message, frames.status().message());
  }
  return sample;
}

transport::RawSampleMsg to_raw_sample(const can::CanSample& sample, const std::string& tool_id,
                                      std::int64_t t_sample_ns) {
  transport::RawSampleMsg message;
  message.tool_id = tool_id;
  message.sequence = sample.sequence;
  message.t_sample_ns = t_sample_ns;
  message.gravity_sensor = transport::GravitySensor::kInclinometer;
  message.alpha_x_deg = sample.alpha_x_deg;
  message.alpha_y_deg = sample.alpha_y_deg;
  message.inclinometer_status = sample.inclinometer_status;
  for (std::size_t i = 0; i < 3; ++i) message.mag_counts[i] = sample.mag_counts[i];
  message.mag_counts_per_gauss = kCountsPerGaussByGainCode.at(sample.gain_code);
  message.magnetometer_status = sample.magnetometer_status;
  message.temperature_c = sample.temperature_c ? *sample.temperature_c : transport::kUndefined;
  return message;
}

}  // namespace mwd::can
