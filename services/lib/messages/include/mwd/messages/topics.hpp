#pragma once
// Which topic carries which message: the topic names, shared by every backend and by the
// recorder, and TopicOf<Msg>, the one map from a message type to its topic. ForEachMessage
// lists the messages once, for code that needs one of something per message.

#include <array>
#include <tuple>

#include "mwd/messages/messages.hpp"

namespace mwd::messages {

inline constexpr const char* kRawSampleTopic = "mwd/raw_sample";
inline constexpr const char* kAttitudeTopic = "mwd/attitude";
inline constexpr const char* kCalibrationTopic = "mwd/mag_calibration";
inline constexpr const char* kSurveyStationTopic = "mwd/survey_station";
inline constexpr const char* kHealthTopic = "mwd/service_health";
inline constexpr const char* kRigDepthTopic = "mwd/rig_depth";
// The solver's kept attitude history: the same attitudes as kAttitudeTopic, on a topic of its
// own that only a catching-up reader matches (a restarted gateway, an owner change, a gap), so
// the deep history costs the live topic nothing. Not a rig topic of its own: it is not in
// kAllTopics (nothing records it; the recorder has the live attitudes).
inline constexpr const char* kAttitudeHistoryTopic = "mwd/attitude_history";

// Every rig topic, in a fixed order: raw sample, attitude, calibration, survey station, health,
// rig depth.
inline constexpr std::array<const char*, 6> kAllTopics{kRawSampleTopic,   kAttitudeTopic,
                                                       kCalibrationTopic, kSurveyStationTopic,
                                                       kHealthTopic,      kRigDepthTopic};

// TopicOf<Msg>::kName; no primary definition, so a type that is not a message does not compile.
template <typename Msg>
struct TopicOf;
template <>
struct TopicOf<RawSampleMsg> {
  static constexpr const char* kName = kRawSampleTopic;
};
template <>
struct TopicOf<AttitudeMsg> {
  static constexpr const char* kName = kAttitudeTopic;
};
template <>
struct TopicOf<MagCalibrationMsg> {
  static constexpr const char* kName = kCalibrationTopic;
};
template <>
struct TopicOf<SurveyStationMsg> {
  static constexpr const char* kName = kSurveyStationTopic;
};
template <>
struct TopicOf<ServiceHealthMsg> {
  static constexpr const char* kName = kHealthTopic;
};
template <>
struct TopicOf<RigDepthMsg> {
  static constexpr const char* kName = kRigDepthTopic;
};

// ForEachMessage<Slot> is std::tuple<Slot<RawSampleMsg>, ..., Slot<RigDepthMsg>> (kAllTopics'
// order).
template <template <typename> class Slot>
using ForEachMessage =
    std::tuple<Slot<RawSampleMsg>, Slot<AttitudeMsg>, Slot<MagCalibrationMsg>,
               Slot<SurveyStationMsg>, Slot<ServiceHealthMsg>, Slot<RigDepthMsg>>;

}  // namespace mwd::messages
