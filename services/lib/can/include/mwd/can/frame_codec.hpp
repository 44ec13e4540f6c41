#pragma once
// The CAN layout of one raw sample: three classic CAN 2.0A data frames (11-bit ids, DLC 8),
// CANopen-like. The id is a function code (high 4 bits) and the tool's node id (low 7 bits,
// 1..127); the payloads are little-endian engineering-unit integers (docs/CAN.md and
// deploy/can/mwd.dbc describe the same layout; a unit test keeps the three in step).
//
//   0x180 + node  inclinometer  sequence u16 | alpha_x i16 0.025 deg | alpha_y i16 | status u16
//   0x280 + node  magnetometer  sequence u16 | Hx i16 counts | Hy i16 | Hz i16
//   0x380 + node  status        sequence u16 | gain u8 | reserved u8 | temp i16 0.1 degC | status
//
// What can fail: encode_sample() refuses (kInvalidArgument) a node id outside 1..127, an angle
// that is NaN or beyond +-90 deg, magnetometer counts outside int16, a gain code above 7, a
// temperature outside +-3276.7 degC. decode_frame() refuses (kInvalidArgument) an id that is
// not ours, a DLC other than 8, and field values no encoder produces.

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>

#include "mwd/core/status.hpp"

namespace mwd::can {

// One classic CAN frame as the codec sees it (the bridge copies to and from struct can_frame).
struct CanFrame {
  std::uint32_t id = 0;  // 11-bit standard id
  std::uint8_t dlc = 0;
  std::array<std::uint8_t, 8> data{};
};

// One raw sample of one tool, in the units the frames carry. The bridge converts it to and from
// transport::RawSampleMsg.
struct CanSample {
  std::uint8_t node_id = 1;
  // 64-bit sample sequence: the frames carry its low 16 bits; the reassembler extends them back.
  std::uint64_t sequence = 0;
  double alpha_x_deg = 0.0;  // ADIS16209 elevations, sent at 0.025 deg/LSB
  double alpha_y_deg = 0.0;
  std::uint16_t inclinometer_status = 0;     // core::SensorStatusBits of the inclinometer
  std::array<std::int32_t, 3> mag_counts{};  // HMC5843 raw counts; -4096 = overflow
  std::uint8_t gain_code = 1;                // HMC5843 Configuration B gain, 0..7
  std::optional<double> temperature_c;       // sent at 0.1 degC; unset = not available
  std::uint16_t magnetometer_status = 0;     // core::SensorStatusBits of the magnetometer
};

enum class FrameKind : std::uint8_t { kInclinometer = 0, kMagnetometer = 1, kStatus = 2 };
inline constexpr std::size_t kFrameKindCount = 3;

// CANopen TPDO1..TPDO3 function codes: the tool is the producer of process data, and the
// lower id of the inclinometer frame wins arbitration, so frames of one sample arrive in order.
inline constexpr std::uint32_t kFunctionInclinometer = 0x180;
inline constexpr std::uint32_t kFunctionMagnetometer = 0x280;
inline constexpr std::uint32_t kFunctionStatus = 0x380;
// CANopen NMT error control (heartbeat / boot-up): a tool announces its start with a boot-up
// frame, 0x700 + node, DLC 1, data 0x00, so a receiver restarts that node's sequence.
inline constexpr std::uint32_t kFunctionHeartbeat = 0x700;
inline constexpr std::uint8_t kBootUpState = 0x00;
inline constexpr std::uint32_t kFunctionMask = 0x780;  // high 4 of the 11 id bits
inline constexpr std::uint32_t kNodeIdMask = 0x07F;
inline constexpr std::uint8_t kMinNodeId = 1;
inline constexpr std::uint8_t kMaxNodeId = 127;
inline constexpr std::uint8_t kFrameDlc = 8;

inline constexpr double kAngleDegPerLsb = 0.025;  // ADIS16209 inclination scale
inline constexpr double kMaxAngleDeg = 90.0;      // +-3600 LSB: fits in 14 bits
inline constexpr double kTemperatureCPerLsb = 0.1;
inline constexpr std::int16_t kTemperatureNotAvailable =
    std::numeric_limits<std::int16_t>::min();  // 0x8000, as in CANopen
inline constexpr std::uint8_t kMaxGainCode = 7;

// One signal of the layout, in DBC terms (start bit of the LSB, Intel byte order). The codec
// packs and unpacks through this table, and the DBC test compares it with deploy/can/mwd.dbc.
struct SignalLayout {
  const char* name;
  FrameKind frame;
  unsigned start_bit;
  unsigned length;
  bool is_signed;
  double factor;
};

enum SignalIndex : std::size_t {
  kIncSequence,
  kIncAlphaX,
  kIncAlphaY,
  kIncStatus,
  kMagSequence,
  kMagX,
  kMagY,
  kMagZ,
  kStaSequence,
  kStaGainCode,
  kStaTemperature,
  kStaStatus,
  kSignalCount
};

inline constexpr std::array<SignalLayout, kSignalCount> kSignals{{
    {"IncSequence", FrameKind::kInclinometer, 0, 16, false, 1.0},
    {"AlphaX", FrameKind::kInclinometer, 16, 16, true, kAngleDegPerLsb},
    {"AlphaY", FrameKind::kInclinometer, 32, 16, true, kAngleDegPerLsb},
    {"IncStatus", FrameKind::kInclinometer, 48, 16, false, 1.0},
    {"MagSequence", FrameKind::kMagnetometer, 0, 16, false, 1.0},
    {"MagX", FrameKind::kMagnetometer, 16, 16, true, 1.0},
    {"MagY", FrameKind::kMagnetometer, 32, 16, true, 1.0},
    {"MagZ", FrameKind::kMagnetometer, 48, 16, true, 1.0},
    {"StaSequence", FrameKind::kStatus, 0, 16, false, 1.0},
    {"GainCode", FrameKind::kStatus, 16, 8, false, 1.0},
    {"Temperature", FrameKind::kStatus, 32, 16, true, kTemperatureCPerLsb},
    {"MagStatus", FrameKind::kStatus, 48, 16, false, 1.0},
}};

// The function code of each frame kind, indexed by FrameKind.
inline constexpr std::array<std::uint32_t, kFrameKindCount> kFunctionCodes{
    kFunctionInclinometer, kFunctionMagnetometer, kFunctionStatus};

constexpr std::uint32_t frame_id(FrameKind kind, std::uint8_t node_id) {
  return kFunctionCodes[static_cast<std::size_t>(kind)] | (node_id & kNodeIdMask);
}
constexpr std::uint8_t node_id_of(std::uint32_t id) {
  return static_cast<std::uint8_t>(id & kNodeIdMask);
}
// The frame kind of an id, or nullopt for an id outside our three function codes (incl. any id
// above 11 bits and node id 0, the CANopen broadcast address).
std::optional<FrameKind> frame_kind_of(std::uint32_t id);

// The boot-up frame of a node (1..127), and which node a frame announces, if it is one.
CanFrame bootup_frame(std::uint8_t node_id);
std::optional<std::uint8_t> bootup_node_of(const CanFrame& frame);

// The three frames of a sample, in the order inclinometer, magnetometer, status.
core::Result<std::array<CanFrame, kFrameKindCount>> encode_sample(const CanSample& sample);

// The fields one frame carries, decoded and range-checked.
struct FrameFields {
  FrameKind kind = FrameKind::kInclinometer;
  std::uint8_t node_id = 0;
  std::uint16_t sequence = 0;  // the low 16 bits of the sample sequence
  CanSample values;            // only this kind's fields are set; sequence left at 0
};
core::Result<FrameFields> decode_frame(const CanFrame& frame);

// Copies the fields of `kind` from `from` into `into` (used to assemble a sample).
void merge_fields(FrameKind kind, const CanSample& from, CanSample& into);

}  // namespace mwd::can
