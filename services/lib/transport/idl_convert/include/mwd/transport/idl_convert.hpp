#pragma once
// Conversion between the message structs (messages.hpp) and the types fastddsgen generates
// from idl/mwd/*.idl: a library of its own (mwd::idl_convert), linked privately by the Fast DDS
// backend and by its tests; the generated types go nowhere else.
//
// Failures: a GravitySensor outside the enum (on either side) is kInvalidArgument; nothing else
// can fail. Values are copied bit for bit (NaN stays NaN).

#include "mwd/base/status.hpp"
#include "mwd/idl/attitude.h"
#include "mwd/idl/attitudePubSubTypes.h"
#include "mwd/idl/mag_calibration.h"
#include "mwd/idl/mag_calibrationPubSubTypes.h"
#include "mwd/idl/raw_sample.h"
#include "mwd/idl/raw_samplePubSubTypes.h"
#include "mwd/idl/rig_depth.h"
#include "mwd/idl/rig_depthPubSubTypes.h"
#include "mwd/idl/service_health.h"
#include "mwd/idl/service_healthPubSubTypes.h"
#include "mwd/idl/survey_station.h"
#include "mwd/idl/survey_stationPubSubTypes.h"
#include "mwd/transport/message_bus.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::transport::fastdds {

base::Status to_idl(const RawSampleMsg& in, idl::RawSample& out);
base::Status from_idl(const idl::RawSample& in, RawSampleMsg& out);

base::Status to_idl(const AttitudeMsg& in, idl::Attitude& out);
base::Status from_idl(const idl::Attitude& in, AttitudeMsg& out);

base::Status to_idl(const MagCalibrationMsg& in, idl::MagCalibration& out);
base::Status from_idl(const idl::MagCalibration& in, MagCalibrationMsg& out);

base::Status to_idl(const SurveyStationMsg& in, idl::SurveyStation& out);
base::Status from_idl(const idl::SurveyStation& in, SurveyStationMsg& out);

base::Status to_idl(const RigDepthMsg& in, idl::RigDepth& out);
base::Status from_idl(const idl::RigDepth& in, RigDepthMsg& out);

base::Status to_idl(const ServiceHealthMsg& in, idl::ServiceHealth& out);
base::Status from_idl(const idl::ServiceHealth& in, ServiceHealthMsg& out);

// Which generated type and topic go with which message.
template <typename Msg>
struct TopicTraits;

template <>
struct TopicTraits<RawSampleMsg> {
  using Idl = idl::RawSample;
  using PubSubType = idl::RawSamplePubSubType;
  static constexpr const char* kTopic = kRawSampleTopic;
};
template <>
struct TopicTraits<AttitudeMsg> {
  using Idl = idl::Attitude;
  using PubSubType = idl::AttitudePubSubType;
  static constexpr const char* kTopic = kAttitudeTopic;
};
template <>
struct TopicTraits<MagCalibrationMsg> {
  using Idl = idl::MagCalibration;
  using PubSubType = idl::MagCalibrationPubSubType;
  static constexpr const char* kTopic = kCalibrationTopic;
};
template <>
struct TopicTraits<SurveyStationMsg> {
  using Idl = idl::SurveyStation;
  using PubSubType = idl::SurveyStationPubSubType;
  static constexpr const char* kTopic = kSurveyStationTopic;
};
template <>
struct TopicTraits<ServiceHealthMsg> {
  using Idl = idl::ServiceHealth;
  using PubSubType = idl::ServiceHealthPubSubType;
  static constexpr const char* kTopic = kHealthTopic;
};
template <>
struct TopicTraits<RigDepthMsg> {
  using Idl = idl::RigDepth;
  using PubSubType = idl::RigDepthPubSubType;
  static constexpr const char* kTopic = kRigDepthTopic;
};

}  // namespace mwd::transport::fastdds
