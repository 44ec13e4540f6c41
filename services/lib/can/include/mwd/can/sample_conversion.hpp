#pragma once
// Between the rig's raw-sample message and the CAN layout's sample.
//
// What can fail: to_can_sample() refuses (kInvalidArgument) what the frames cannot carry
// exactly: a tool with a tri-axial accelerometer (the layout has inclinometer angles only), a
// magnetometer gain that is not one of the HMC5843's eight, counts outside int16
// (counts are rounded to whole counts, the sensor's resolution, as angles are to 0.025 deg), status
// bits above 16 bits, and whatever encode_sample() refuses.

#include <array>
#include <string>

#include "mwd/can/frame_codec.hpp"
#include "mwd/core/status.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::can {

// HMC5843 Configuration B gain codes 0..7, counts per gauss (docs/CAN.md, the DBC's VAL_).
inline constexpr std::array<double, 8> kCountsPerGaussByGainCode{1620, 1300, 970, 780,
                                                                 530,  460,  390, 280};

core::Result<can::CanSample> to_can_sample(const transport::RawSampleMsg& message,
                                           std::uint8_t node_id);

// t_sample_ns: the frames carry no tool clock; the bridge gives the kernel receive time.
transport::RawSampleMsg to_raw_sample(const can::CanSample& sample, const std::string& tool_id,
                                      std::int64_t t_sample_ns);

}  // namespace mwd::can
