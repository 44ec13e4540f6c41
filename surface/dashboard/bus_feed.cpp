#include "bus_feed.hpp"

#include <string>

#include "json_messages.hpp"
#include "mwd/recorder/dds_recorder.hpp"
#include "mwd/transport/fastdds_topics.hpp"

namespace mwd::dashboard {
namespace {

std::uint32_t cdr_channel(std::size_t topic_index) {
  return static_cast<std::uint32_t>(2 * topic_index + 1);
}
std::uint32_t json_channel(std::size_t topic_index) {
  return static_cast<std::uint32_t>(2 * topic_index + 2);
}
std::size_t topic_index(const char* topic) {
  const auto& topics = transport::fastdds_topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (topics[i].topic == topic) return i;
  }
  return topics.size();
}

// The verbatim samples to their cdr channel.
class CdrSink final : public recorder::SampleSink {
 public:
  explicit CdrSink(DashboardServer& server) : server_(server) {}
  void on_sample(recorder::ReceivedSample&& sample) override {
    const std::uint32_t channel = cdr_channel(sample.topic_index);
    if (!server_.wants(channel)) return;
    server_.post_channel_message(channel, std::string(sample.data.begin(), sample.data.end()),
                                 static_cast<std::uint64_t>(sample.reception_timestamp_ns));
  }

 private:
  DashboardServer& server_;
};

}  // namespace

std::vector<foxglove::Channel> rig_channels() {
  std::vector<foxglove::Channel> channels;
  const auto& topics = transport::fastdds_topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    channels.push_back(
        {cdr_channel(i), topics[i].topic, "cdr", topics[i].type_name, topics[i].idl, "omgidl"});
    channels.push_back({json_channel(i), topics[i].topic, "json", topics[i].type_name,
                        json_schema_for_topic(topics[i].topic).dump(), "jsonschema"});
  }
  return channels;
}

struct BusFeed::Impl {
  std::unique_ptr<CdrSink> sink;
  std::unique_ptr<recorder::DdsRecorder> raw;
  std::vector<std::unique_ptr<transport::Subscription>> subscriptions;
};

BusFeed::BusFeed(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BusFeed::~BusFeed() {
  if (impl_->raw) impl_->raw->stop();
  impl_->subscriptions.clear();
}

core::Result<std::unique_ptr<BusFeed>> BusFeed::start(transport::MessageBus& bus,
                                                      const transport::FastDdsBusConfig& raw_bus,
                                                      DashboardServer& server) {
  auto impl = std::make_unique<Impl>();

  // A typed message to its json channel (when someone listens) and, for the page's topics,
  // to the model.
  const auto to_json_channel = [&server](std::uint32_t channel, const auto& msg,
                                         const transport::ReceiveInfo& info) {
    if (!server.wants(channel)) return;
    server.post_channel_message(channel, to_json(msg).dump(),
                                static_cast<std::uint64_t>(info.reception_timestamp_ns));
  };
  const std::uint32_t attitude_json = json_channel(topic_index(transport::kAttitudeTopic));
  const std::uint32_t station_json = json_channel(topic_index(transport::kSurveyStationTopic));
  const std::uint32_t health_json = json_channel(topic_index(transport::kHealthTopic));
  const std::uint32_t depth_json = json_channel(topic_index(transport::kRigDepthTopic));
  const std::uint32_t raw_json = json_channel(topic_index(transport::kRawSampleTopic));
  const std::uint32_t calibration_json = json_channel(topic_index(transport::kCalibrationTopic));

  std::vector<core::Result<std::unique_ptr<transport::Subscription>>> results;
  results.push_back(bus.subscribe<transport::AttitudeMsg>(
      [&server, to_json_channel, attitude_json](const transport::AttitudeMsg& msg,
                                                const transport::ReceiveInfo& info) {
        server.post_model([msg](DashboardModel& m, std::int64_t now) { m.on_attitude(msg, now); });
        to_json_channel(attitude_json, msg, info);
      }));
  results.push_back(bus.subscribe<transport::SurveyStationMsg>(
      [&server, to_json_channel, station_json](const transport::SurveyStationMsg& msg,
                                               const transport::ReceiveInfo& info) {
        server.post_model([msg](DashboardModel& m, std::int64_t now) { m.on_station(msg, now); });
        to_json_channel(station_json, msg, info);
      }));
  results.push_back(bus.subscribe<transport::ServiceHealthMsg>(
      [&server, to_json_channel, health_json](const transport::ServiceHealthMsg& msg,
                                              const transport::ReceiveInfo& info) {
        server.post_model([msg](DashboardModel& m, std::int64_t now) { m.on_health(msg, now); });
        to_json_channel(health_json, msg, info);
      }));
  results.push_back(bus.subscribe<transport::RigDepthMsg>(
      [&server, to_json_channel, depth_json](const transport::RigDepthMsg& msg,
                                             const transport::ReceiveInfo& info) {
        server.post_model([msg](DashboardModel& m, std::int64_t now) { m.on_depth(msg, now); });
        to_json_channel(depth_json, msg, info);
      }));
  results.push_back(bus.subscribe<transport::RawSampleMsg>(
      [to_json_channel, raw_json](const transport::RawSampleMsg& msg,
                                  const transport::ReceiveInfo& info) {
        to_json_channel(raw_json, msg, info);
      }));
  results.push_back(bus.subscribe<transport::MagCalibrationMsg>(
      [to_json_channel, calibration_json](const transport::MagCalibrationMsg& msg,
                                          const transport::ReceiveInfo& info) {
        to_json_channel(calibration_json, msg, info);
      }));
  for (auto& r : results) {
    if (!r.ok()) return r.status();
    impl->subscriptions.push_back(std::move(r).value());
  }

  std::vector<std::string> topics;
  for (const auto& t : transport::fastdds_topics()) topics.push_back(t.topic);
  auto raw = recorder::DdsRecorder::create(raw_bus, topics);
  if (!raw.ok()) return raw.status();
  impl->raw = std::move(raw).value();
  impl->sink = std::make_unique<CdrSink>(server);
  if (auto s = impl->raw->start(*impl->sink); !s.ok()) return s;
  return std::unique_ptr<BusFeed>(new BusFeed(std::move(impl)));
}

}  // namespace mwd::dashboard
