#include "mwd/transport/fastdds_topics.hpp"

#include "mwd/idl/idl_text.hpp"
#include "mwd/messages/topics.hpp"
#include "mwd_embedded_profiles.hpp"

namespace mwd::transport {
namespace {

FastDdsTopic describe(const char* topic, const char* type_name, const char* idl) {
  const std::string name = topic;
  return FastDdsTopic{name, type_name, idl, name + ".writer", name + ".reader", true};
}

}  // namespace

const std::vector<FastDdsTopic>& fastdds_topics() {
  // The type names are fastddsgen's: module path and struct name (a test pins them).
  static const std::vector<FastDdsTopic> topics{
      describe(messages::kRawSampleTopic, "mwd::idl::RawSample", idl::text::kRawSample),
      describe(messages::kAttitudeTopic, "mwd::idl::Attitude", idl::text::kAttitude),
      describe(messages::kCalibrationTopic, "mwd::idl::MagCalibration", idl::text::kMagCalibration),
      describe(messages::kSurveyStationTopic, "mwd::idl::SurveyStation", idl::text::kSurveyStation),
      describe(messages::kHealthTopic, "mwd::idl::ServiceHealth", idl::text::kServiceHealth),
      describe(messages::kRigDepthTopic, "mwd::idl::RigDepth", idl::text::kRigDepth),
  };
  return topics;
}

const FastDdsTopic* find_fastdds_topic(const std::string& topic) {
  for (const FastDdsTopic& candidate : fastdds_topics()) {
    if (candidate.topic == topic) return &candidate;
  }
  return nullptr;
}

const char* embedded_qos_profiles() {
  return fastdds::kEmbeddedProfiles;
}

}  // namespace mwd::transport
