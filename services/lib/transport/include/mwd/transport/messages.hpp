#pragma once
// The message structs (mwd/messages/messages.hpp), under the transport's names.

#include "mwd/messages/messages.hpp"

namespace mwd::transport {

using messages::AttitudeMsg;
using messages::GravitySensor;
using messages::kUndefined;
using messages::MagCalibrationMsg;
using messages::RawSampleMsg;
using messages::RigDepthMsg;
using messages::ServiceHealthMsg;
using messages::SurveyStationMsg;

}  // namespace mwd::transport
