#pragma once
// A participant, a publisher and a subscriber from the project's XML profiles (built-in or a
// file), and topics registered with the verbatim payload type. Shared by the recorder and the
// replayer; the participant is deleted after every entity it contains.
//
// What can fail: open (kIoError: profiles file unreadable, participant refused; kParseError:
// profiles not parseable; kInvalidArgument: unknown participant profile, domain id out of
// range), topic (kInvalidArgument: not a rig type; kIoError: Fast DDS refused it).

#include <map>
#include <memory>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "mwd/core/status.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::recorder::dds_detail {

class DdsSession {
 public:
  static core::Result<std::unique_ptr<DdsSession>> open(const transport::FastDdsBusConfig& config);
  ~DdsSession();
  DdsSession(const DdsSession&) = delete;
  DdsSession& operator=(const DdsSession&) = delete;

  core::Result<eprosima::fastdds::dds::Topic*> topic(const std::string& topic_name,
                                                     const std::string& type_name);

  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }
  const transport::FastDdsBusConfig& config() const { return config_; }
  const std::string& source() const { return source_; }  // where the profiles came from

 private:
  DdsSession() = default;

  std::shared_ptr<eprosima::fastdds::dds::DomainParticipantFactory> factory_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  transport::FastDdsBusConfig config_;
  std::string source_;
};

}  // namespace mwd::recorder::dds_detail
