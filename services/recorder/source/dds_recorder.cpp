#include "mwd/recorder/dds_recorder.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "dds_session.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "payload_type.hpp"

namespace mwd::recorder {
namespace {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class RecordListener final : public dds::DataReaderListener {
 public:
  RecordListener(std::size_t index, SampleSink& sink) : index_(index), sink_(sink) {}

  void on_data_available(dds::DataReader* reader) override {
    dds_detail::Payload payload;
    dds::SampleInfo info;
    while (reader->take_next_sample(&payload, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;  // a dispose or unregister: no payload
      ReceivedSample sample;
      sample.topic_index = index_;
      sample.data = std::move(payload.bytes);
      payload.bytes = {};
      sample.source_timestamp_ns = info.source_timestamp.to_ns();
      const std::int64_t reception = info.reception_timestamp.to_ns();
      // Fast DDS leaves the reception time unset on some paths: the time of taking is the
      // next best arrival time.
      sample.reception_timestamp_ns = reception > 0 ? reception : runtime::wall_clock_ns();
      ++received_;
      sink_.on_sample(std::move(sample));
    }
  }
  void on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) override {
    lost_ = static_cast<std::uint64_t>(status.total_count);
  }
  void on_sample_rejected(dds::DataReader*, const dds::SampleRejectedStatus& status) override {
    rejected_ = static_cast<std::uint64_t>(status.total_count);
  }
  void on_subscription_matched(dds::DataReader*,
                               const dds::SubscriptionMatchedStatus& status) override {
    matched_ = status.current_count;
  }

  TopicCounts counts() const { return {received_.load(), lost_.load(), rejected_.load()}; }
  int matched() const { return matched_.load(); }

 private:
  std::size_t index_;
  SampleSink& sink_;
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<int> matched_{0};
};

}  // namespace

struct DdsRecorder::Impl {
  std::unique_ptr<dds_detail::DdsSession> session;
  std::vector<RecordTopic> topics;
  std::vector<dds::Topic*> dds_topics;
  std::vector<dds::DataReaderQos> reader_qos;
  std::vector<std::unique_ptr<RecordListener>> listeners;
  std::vector<dds::DataReader*> readers;
};

DdsRecorder::DdsRecorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsRecorder::~DdsRecorder() {
  stop();
}

core::Result<std::unique_ptr<DdsRecorder>> DdsRecorder::create(
    const transport::FastDdsBusConfig& bus, const std::vector<std::string>& topics) {
  auto impl = std::make_unique<Impl>();
  auto session = dds_detail::DdsSession::open(bus);
  if (!session.ok()) return session.status();
  impl->session = std::move(session).value();
  for (const std::string& name : topics) {
    const transport::FastDdsTopic* rig = transport::find_fastdds_topic(name);
    if (rig == nullptr) {
      return core::Status{core::StatusCode::kInvalidArgument,
                          "topic '" + name + "' is not one of the rig's (its type is unknown)"};
    }
    auto topic = impl->session->topic(rig->topic, rig->type_name);
    if (!topic.ok()) return topic.status();
    const std::string writer_profile =
        transport::endpoint_profile(bus, bus.writer_profiles, name, ".writer");
    // The recorder's own reader profile: KEEP_ALL, deep enough to lose nothing (deploy/fastdds/).
    const std::string reader_profile =
        transport::endpoint_profile(bus, bus.reader_profiles, name, ".recorder.reader");
    dds::DataWriterQos writer_qos;
    if (impl->session->publisher().get_datawriter_qos_from_profile(writer_profile, writer_qos) !=
        ReturnCode_t::RETCODE_OK) {
      return core::Status{
          core::StatusCode::kInvalidArgument,
          "no data_writer profile '" + writer_profile + "' in " + impl->session->source()};
    }
    dds::DataReaderQos reader_qos;
    if (impl->session->subscriber().get_datareader_qos_from_profile(reader_profile, reader_qos) !=
        ReturnCode_t::RETCODE_OK) {
      return core::Status{
          core::StatusCode::kInvalidArgument,
          "no data_reader profile '" + reader_profile + "' in " + impl->session->source()};
    }
    if (reader_qos.history().kind != dds::KEEP_ALL_HISTORY_QOS) {
      return core::Status{
          core::StatusCode::kInvalidArgument,
          "profile '" + reader_profile +
              "' must keep all history (KEEP_ALL): a recorder must not lose samples"};
    }

    RecordTopic record;
    record.topic = rig->topic;
    record.type_name = rig->type_name;
    record.idl = rig->idl;
    record.qos.reliable = writer_qos.reliability().kind == dds::RELIABLE_RELIABILITY_QOS;
    record.qos.transient_local = writer_qos.durability().kind != dds::VOLATILE_DURABILITY_QOS;
    record.qos.exclusive_ownership = writer_qos.ownership().kind == dds::EXCLUSIVE_OWNERSHIP_QOS;
    record.qos.keyed = rig->keyed;
    impl->topics.push_back(std::move(record));
    impl->dds_topics.push_back(*topic);
    impl->reader_qos.push_back(reader_qos);
  }
  return std::unique_ptr<DdsRecorder>(new DdsRecorder(std::move(impl)));
}

const std::vector<RecordTopic>& DdsRecorder::topics() const {
  return impl_->topics;
}

core::Status DdsRecorder::start(SampleSink& sink) {
  for (std::size_t i = 0; i < impl_->topics.size(); ++i) {
    impl_->listeners.push_back(std::make_unique<RecordListener>(i, sink));
    // The listener is in place before the first sample (a durable topic's history) arrives.
    dds::DataReader* reader = impl_->session->subscriber().create_datareader(
        impl_->dds_topics[i], impl_->reader_qos[i], impl_->listeners.back().get());
    if (reader == nullptr) {
      stop();
      return {core::StatusCode::kIoError, "Fast DDS refused a reader of " + impl_->topics[i].topic};
    }
    impl_->readers.push_back(reader);
  }
  return {};
}

void DdsRecorder::stop() {
  if (impl_->readers.empty()) return;
  for (std::size_t i = 0; i < impl_->readers.size(); ++i) {
    // Fast DDS calls the listener under the reader's lock, which deleting it takes too.
    (void)impl_->readers[i]->set_listener(nullptr);
    (void)impl_->session->subscriber().delete_datareader(impl_->readers[i]);
  }
  impl_->readers.clear();
}

TopicCounts DdsRecorder::counts(std::size_t topic_index) const {
  if (topic_index >= impl_->listeners.size()) return {};
  return impl_->listeners[topic_index]->counts();
}

int DdsRecorder::matched_writers(std::size_t topic_index) const {
  if (topic_index >= impl_->listeners.size()) return 0;
  return impl_->listeners[topic_index]->matched();
}

}  // namespace mwd::recorder
