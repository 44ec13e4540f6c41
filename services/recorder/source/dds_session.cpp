#include "dds_session.hpp"

#include <fstream>

#include <fastdds/dds/topic/TypeSupport.hpp>

#include "mwd/transport/fastdds_security.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "payload_type.hpp"

namespace mwd::recorder::dds_detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

core::Result<std::unique_ptr<DdsSession>> DdsSession::open(
    const transport::FastDdsBusConfig& config) {
  if (config.domain_id < 0 || config.domain_id > transport::kMaxDomainId) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "domain id " + std::to_string(config.domain_id) + " is not in 0.." +
                            std::to_string(transport::kMaxDomainId)};
  }
  std::unique_ptr<DdsSession> session(new DdsSession());
  session->config_ = config;
  session->factory_ = dds::DomainParticipantFactory::get_shared_instance();
  // One session per process: the profiles are loaded once.
  if (config.qos_file.empty()) {
    session->source_ = "the built-in profiles";
    const std::string xml = transport::embedded_qos_profiles();
    if (session->factory_->load_XML_profiles_string(xml.c_str(), xml.size()) !=
        ReturnCode_t::RETCODE_OK) {
      return core::Status{core::StatusCode::kParseError,
                          "Fast DDS cannot parse the built-in profiles"};
    }
  } else {
    session->source_ = "'" + config.qos_file + "'";
    if (!std::ifstream(config.qos_file).good()) {
      return core::Status{core::StatusCode::kIoError,
                          "cannot read Fast DDS profiles file '" + config.qos_file + "'"};
    }
    if (session->factory_->load_XML_profiles_file(config.qos_file) != ReturnCode_t::RETCODE_OK) {
      return core::Status{core::StatusCode::kParseError,
                          "Fast DDS cannot parse profiles file '" + config.qos_file + "'"};
    }
  }
  dds::DomainParticipantQos qos;
  if (session->factory_->get_participant_qos_from_profile(config.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return core::Status{
        core::StatusCode::kInvalidArgument,
        "no participant profile '" + config.participant_profile + "' in " + session->source_};
  }
  qos.name(config.participant_name);
  if (auto status = transport::add_security(config, qos); !status.ok()) return status;
  session->participant_ =
      session->factory_->create_participant(static_cast<dds::DomainId_t>(config.domain_id), qos);
  if (session->participant_ == nullptr) {
    return core::Status{core::StatusCode::kIoError,
                        "Fast DDS could not start a participant on domain " +
                            std::to_string(config.domain_id) + transport::security_note(config)};
  }
  if (const std::string secured = transport::security_on_line(config);
      !secured.empty() && config.logger) {
    config.logger->info("{}", secured);
  }
  session->publisher_ = session->participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  session->subscriber_ = session->participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (session->publisher_ == nullptr || session->subscriber_ == nullptr) {
    return core::Status{core::StatusCode::kIoError,
                        "Fast DDS could not create a publisher and a subscriber"};
  }
  return session;
}

DdsSession::~DdsSession() {
  if (participant_ == nullptr) return;
  // Readers and writers were deleted by their owners; the rest goes with the participant.
  (void)participant_->delete_contained_entities();
  (void)factory_->delete_participant(participant_);
}

core::Result<dds::Topic*> DdsSession::topic(const std::string& topic_name,
                                            const std::string& type_name) {
  if (auto it = topics_.find(topic_name); it != topics_.end()) return it->second;
  auto rig_type = make_rig_type(type_name);
  if (!rig_type) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "type '" + type_name + "' is not one of the rig's"};
  }
  dds::TypeSupport type(new PayloadType(std::move(rig_type)));
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    return core::Status{core::StatusCode::kIoError, "Fast DDS refused type " + type_name};
  }
  dds::Topic* created = participant_->create_topic(topic_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (created == nullptr) {
    return core::Status{core::StatusCode::kIoError, "Fast DDS refused topic " + topic_name};
  }
  topics_[topic_name] = created;
  return created;
}

}  // namespace mwd::recorder::dds_detail
