#include "mwd/recorder/dds_replayer.hpp"

#include <map>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "dds_session.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "payload_type.hpp"

namespace mwd::recorder {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct ReplayWriter {
  std::string topic;
  dds::DataWriter* writer = nullptr;
  dds_detail::Payload scratch;  // reused: one copy per message, no allocation once grown
};

}  // namespace

struct DdsReplayer::Impl {
  std::unique_ptr<dds_detail::DdsSession> session;
  std::map<std::uint16_t, ReplayWriter> writers;
};

DdsReplayer::DdsReplayer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

DdsReplayer::~DdsReplayer() {
  for (auto& [id, w] : impl_->writers) {
    (void)impl_->session->publisher().delete_datawriter(w.writer);
  }
}

core::Result<std::unique_ptr<DdsReplayer>> DdsReplayer::create(
    const transport::FastDdsBusConfig& bus) {
  auto impl = std::make_unique<Impl>();
  auto session = dds_detail::DdsSession::open(bus);
  if (!session.ok()) return session.status();
  impl->session = std::move(session).value();
  return std::unique_ptr<DdsReplayer>(new DdsReplayer(std::move(impl)));
}

core::Status DdsReplayer::add_channel(std::uint16_t channel_id, const std::string& topic,
                                      const std::string& type_name) {
  const transport::FastDdsTopic* rig = transport::find_fastdds_topic(topic);
  if (rig == nullptr || rig->type_name != type_name) {
    return {core::StatusCode::kInvalidArgument,
            "topic '" + topic + "' with type '" + type_name + "' is not one of the rig's"};
  }
  auto dds_topic = impl_->session->topic(topic, type_name);
  if (!dds_topic.ok()) return dds_topic.status();
  const transport::FastDdsBusConfig& bus = impl_->session->config();
  const std::string profile =
      transport::endpoint_profile(bus, bus.writer_profiles, topic, ".writer");
  dds::DataWriterQos qos;
  if (impl_->session->publisher().get_datawriter_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    return {core::StatusCode::kInvalidArgument,
            "no data_writer profile '" + profile + "' in " + impl_->session->source()};
  }
  dds::DataWriter* writer = impl_->session->publisher().create_datawriter(*dds_topic, qos);
  if (writer == nullptr) {
    return {core::StatusCode::kIoError, "Fast DDS refused a writer of " + topic};
  }
  impl_->writers[channel_id] = ReplayWriter{topic, writer, {}};
  return {};
}

core::Status DdsReplayer::publish(std::uint16_t channel_id, const std::uint8_t* data,
                                  std::size_t size) {
  const auto it = impl_->writers.find(channel_id);
  if (it == impl_->writers.end()) {
    return {core::StatusCode::kInvalidArgument,
            "channel " + std::to_string(channel_id) + " is not replayed"};
  }
  ReplayWriter& w = it->second;
  w.scratch.bytes.assign(data, data + size);
  if (!w.writer->write(&w.scratch)) {
    return {core::StatusCode::kIoError,
            "Fast DDS did not take a sample of " + w.topic +
                " (a payload its type cannot decode, or a full history)"};
  }
  return {};
}

std::vector<std::string> DdsReplayer::wait_for_readers(std::chrono::milliseconds timeout,
                                                       const std::function<bool()>& stop) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<std::string> missing;
  for (;;) {
    missing.clear();
    for (const auto& [id, w] : impl_->writers) {
      dds::PublicationMatchedStatus status;
      if (w.writer->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK ||
          status.current_count == 0) {
        missing.push_back(w.topic);
      }
    }
    if (missing.empty() || std::chrono::steady_clock::now() >= deadline || (stop && stop())) {
      return missing;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool DdsReplayer::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const eprosima::fastrtps::Duration_t max_wait(static_cast<std::int32_t>(ns / 1000000000),
                                                static_cast<std::uint32_t>(ns % 1000000000));
  bool all = true;
  for (auto& [id, w] : impl_->writers) {
    all = w.writer->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK && all;
  }
  return all;
}

}  // namespace mwd::recorder
