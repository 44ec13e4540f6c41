#include "mwd/can/frame_codec.hpp"

#include <cmath>
#include <string>
#include <utility>

namespace mwd::can {
namespace {

core::Status invalid(std::string message) {
  return {core::StatusCode::kInvalidArgument, std::move(message)};
}

// Intel (little-endian) bit packing of one signal, as a DBC "@1" signal.
void put_signal(CanFrame& frame, SignalIndex index, std::int64_t value) {
  const SignalLayout& s = kSignals[index];
  const auto raw = static_cast<std::uint64_t>(value);
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    const auto mask = static_cast<std::uint8_t>(1u << (bit % 8));
    if ((raw >> i) & 1u) {
      frame.data[bit / 8] = static_cast<std::uint8_t>(frame.data[bit / 8] | mask);
    } else {
      frame.data[bit / 8] = static_cast<std::uint8_t>(frame.data[bit / 8] & ~mask);
    }
  }
}

std::int64_t get_signal(const CanFrame& frame, SignalIndex index) {
  const SignalLayout& s = kSignals[index];
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < s.length; ++i) {
    const unsigned bit = s.start_bit + i;
    raw |= static_cast<std::uint64_t>((frame.data[bit / 8] >> (bit % 8)) & 1u) << i;
  }
  if (s.is_signed && ((raw >> (s.length - 1)) & 1u)) {
    raw |= ~std::uint64_t{0} << s.length;  // sign extension
  }
  return static_cast<std::int64_t>(raw);
}

core::Result<std::int64_t> angle_lsb(double deg, const char* name) {
  if (!std::isfinite(deg)) {
    return invalid(std::string(name) + " is not a finite angle");
  }
  if (std::fabs(deg) > kMaxAngleDeg) {
    return invalid(std::string(name) + " = " + std::to_string(deg) + " deg is beyond +-90 deg");
  }
  return static_cast<std::int64_t>(std::lround(deg / kAngleDegPerLsb));
}

constexpr std::int64_t kMaxAngleLsb = 3600;  // 90 deg / 0.025 deg

}  // namespace

std::optional<FrameKind> frame_kind_of(std::uint32_t id) {
  if (id > 0x7FF || node_id_of(id) < kMinNodeId) {
    return std::nullopt;
  }
  for (std::size_t k = 0; k < kFrameKindCount; ++k) {
    if ((id & kFunctionMask) == kFunctionCodes[k]) {
      return static_cast<FrameKind>(k);
    }
  }
  return std::nullopt;
}

core::Result<std::array<CanFrame, kFrameKindCount>> encode_sample(const CanSample& sample) {
  if (sample.node_id < kMinNodeId || sample.node_id > kMaxNodeId) {
    return invalid("node id " + std::to_string(sample.node_id) + " is outside 1..127");
  }
  const auto ax = angle_lsb(sample.alpha_x_deg, "alpha_x");
  if (!ax.ok()) return ax.status();
  const auto ay = angle_lsb(sample.alpha_y_deg, "alpha_y");
  if (!ay.ok()) return ay.status();
  for (std::size_t i = 0; i < 3; ++i) {
    const std::int32_t c = sample.mag_counts[i];
    if (c < std::numeric_limits<std::int16_t>::min() ||
        c > std::numeric_limits<std::int16_t>::max()) {
      return invalid("magnetometer count " + std::to_string(c) + " on axis " + std::to_string(i) +
                     " does not fit int16");
    }
  }
  if (sample.gain_code > kMaxGainCode) {
    return invalid("gain code " + std::to_string(sample.gain_code) + " is outside 0..7");
  }
  std::int64_t temperature = kTemperatureNotAvailable;
  if (sample.temperature_c) {
    const double t = *sample.temperature_c;
    const double lsb = std::isfinite(t) ? std::round(t / kTemperatureCPerLsb) : 0.0;
    // The lowest code means "not available", so it is not a temperature.
    if (!std::isfinite(t) || lsb <= kTemperatureNotAvailable ||
        lsb > std::numeric_limits<std::int16_t>::max()) {
      return invalid("temperature " + std::to_string(t) + " degC is outside +-3276.7 degC");
    }
    temperature = static_cast<std::int64_t>(lsb);
  }

  std::array<CanFrame, kFrameKindCount> frames{};
  for (std::size_t k = 0; k < kFrameKindCount; ++k) {
    frames[k].id = frame_id(static_cast<FrameKind>(k), sample.node_id);
    frames[k].dlc = kFrameDlc;
  }
  const auto seq = static_cast<std::int64_t>(sample.sequence & 0xFFFFu);
  CanFrame& inc = frames[static_cast<std::size_t>(FrameKind::kInclinometer)];
  put_signal(inc, kIncSequence, seq);
  put_signal(inc, kIncAlphaX, *ax);
  put_signal(inc, kIncAlphaY, *ay);
  put_signal(inc, kIncStatus, sample.inclinometer_status);
  CanFrame& mag = frames[static_cast<std::size_t>(FrameKind::kMagnetometer)];
  put_signal(mag, kMagSequence, seq);
  put_signal(mag, kMagX, sample.mag_counts[0]);
  put_signal(mag, kMagY, sample.mag_counts[1]);
  put_signal(mag, kMagZ, sample.mag_counts[2]);
  CanFrame& sta = frames[static_cast<std::size_t>(FrameKind::kStatus)];
  put_signal(sta, kStaSequence, seq);
  put_signal(sta, kStaGainCode, sample.gain_code);
  put_signal(sta, kStaTemperature, temperature);
  put_signal(sta, kStaStatus, sample.magnetometer_status);
  return frames;
}

core::Result<FrameFields> decode_frame(const CanFrame& frame) {
  const auto kind = frame_kind_of(frame.id);
  if (!kind) {
    return invalid("CAN id " + std::to_string(frame.id) + " is not a sample frame");
  }
  if (frame.dlc != kFrameDlc) {
    return invalid("CAN id " + std::to_string(frame.id) + " has DLC " + std::to_string(frame.dlc) +
                   ", expected 8");
  }
  FrameFields fields;
  fields.kind = *kind;
  fields.node_id = node_id_of(frame.id);
  fields.values.node_id = fields.node_id;
  CanSample& v = fields.values;
  switch (*kind) {
    case FrameKind::kInclinometer: {
      fields.sequence = static_cast<std::uint16_t>(get_signal(frame, kIncSequence));
      const std::int64_t ax = get_signal(frame, kIncAlphaX);
      const std::int64_t ay = get_signal(frame, kIncAlphaY);
      if (ax < -kMaxAngleLsb || ax > kMaxAngleLsb || ay < -kMaxAngleLsb || ay > kMaxAngleLsb) {
        return invalid("inclinometer frame carries an angle beyond +-90 deg");
      }
      v.alpha_x_deg = static_cast<double>(ax) * kAngleDegPerLsb;
      v.alpha_y_deg = static_cast<double>(ay) * kAngleDegPerLsb;
      v.inclinometer_status = static_cast<std::uint16_t>(get_signal(frame, kIncStatus));
      break;
    }
    case FrameKind::kMagnetometer:
      fields.sequence = static_cast<std::uint16_t>(get_signal(frame, kMagSequence));
      v.mag_counts = {static_cast<std::int32_t>(get_signal(frame, kMagX)),
                      static_cast<std::int32_t>(get_signal(frame, kMagY)),
                      static_cast<std::int32_t>(get_signal(frame, kMagZ))};
      break;
    case FrameKind::kStatus: {
      fields.sequence = static_cast<std::uint16_t>(get_signal(frame, kStaSequence));
      const std::int64_t gain = get_signal(frame, kStaGainCode);
      if (gain > kMaxGainCode) {
        return invalid("status frame carries gain code " + std::to_string(gain) + " above 7");
      }
      v.gain_code = static_cast<std::uint8_t>(gain);
      const std::int64_t t = get_signal(frame, kStaTemperature);
      if (t == kTemperatureNotAvailable) {
        v.temperature_c.reset();
      } else {
        v.temperature_c = static_cast<double>(t) * kTemperatureCPerLsb;
      }
      v.magnetometer_status = static_cast<std::uint16_t>(get_signal(frame, kStaStatus));
      break;
    }
  }
  return fields;
}

void merge_fields(FrameKind kind, const CanSample& from, CanSample& into) {
  switch (kind) {
    case FrameKind::kInclinometer:
      into.alpha_x_deg = from.alpha_x_deg;
      into.alpha_y_deg = from.alpha_y_deg;
      into.inclinometer_status = from.inclinometer_status;
      break;
    case FrameKind::kMagnetometer:
      into.mag_counts = from.mag_counts;
      break;
    case FrameKind::kStatus:
      into.gain_code = from.gain_code;
      into.temperature_c = from.temperature_c;
      into.magnetometer_status = from.magnetometer_status;
      break;
  }
}

CanFrame bootup_frame(std::uint8_t node_id) {
  CanFrame frame;
  frame.id = kFunctionHeartbeat | (node_id & kNodeIdMask);
  frame.dlc = 1;
  frame.data[0] = kBootUpState;
  return frame;
}

std::optional<std::uint8_t> bootup_node_of(const CanFrame& frame) {
  const std::uint8_t node = node_id_of(frame.id);
  if ((frame.id & ~kNodeIdMask) != kFunctionHeartbeat || node < kMinNodeId || frame.dlc != 1 ||
      frame.data[0] != kBootUpState) {
    return std::nullopt;
  }
  return node;
}

}  // namespace mwd::can
