#include "bus_feed.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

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

// The verbatim samples to their cdr channel. rig_topic maps the readers' topic index (of the
// subset being read) to the rig topic's index.
class CdrSink final : public recorder::SampleSink {
 public:
  CdrSink(DashboardServer& server, std::vector<std::size_t> rig_topic)
      : server_(server), rig_topic_(std::move(rig_topic)) {}
  void on_sample(recorder::ReceivedSample&& sample) override {
    if (sample.topic_index >= rig_topic_.size()) return;
    const std::uint32_t channel = cdr_channel(rig_topic_[sample.topic_index]);
    if (!server_.wants(channel)) return;
    server_.post_channel_message(channel, std::string(sample.data.begin(), sample.data.end()),
                                 static_cast<std::uint64_t>(sample.reception_timestamp_ns));
  }

 private:
  DashboardServer& server_;
  std::vector<std::size_t> rig_topic_;
};

constexpr auto kDemandPoll = std::chrono::milliseconds(250);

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

// The raw samples are read only while a Foxglove client asks for them: they are the rig's busiest
// topic (a tool's full rate), nothing on the page needs them, and they are volatile, so a reader
// that joins late costs the writer nothing. The other topics' verbatim (cdr) readers are made
// at start: they keep history (TRANSIENT_LOCAL), and a reader joining a running rig would have
// the solver send each tool's whole kept history at once, which stalls its live output. A
// thread polls the subscriber counts, so the server's threads never create or delete DDS
// entities.
struct BusFeed::Impl {
  Impl(transport::MessageBus& typed_bus, transport::FastDdsBusConfig raw_config,
       DashboardServer& dashboard, std::shared_ptr<spdlog::logger> log)
      : bus(typed_bus), raw_bus(std::move(raw_config)), server(dashboard), logger(std::move(log)) {}

  void follow_demand();
  void update_raw_samples();
  void update_verbatim();

  transport::MessageBus& bus;
  const transport::FastDdsBusConfig raw_bus;
  DashboardServer& server;
  std::shared_ptr<spdlog::logger> logger;
  std::vector<std::unique_ptr<transport::Subscription>> subscriptions;

  std::unique_ptr<transport::Subscription> raw_samples;  // while the raw json channel is wanted
  std::unique_ptr<CdrSink> raw_sink;                     // while the raw cdr channel is wanted
  std::unique_ptr<recorder::DdsRecorder> raw_verbatim;
  std::unique_ptr<CdrSink> steady_sink;  // every other topic, verbatim, from the start
  std::unique_ptr<recorder::DdsRecorder> steady_verbatim;

  std::mutex mutex;
  std::condition_variable wake;
  bool stopping = false;
  std::thread demand;
};

void BusFeed::Impl::follow_demand() {
  std::unique_lock<std::mutex> lock(mutex);
  while (!stopping) {
    lock.unlock();
    update_raw_samples();
    update_verbatim();
    lock.lock();
    wake.wait_for(lock, kDemandPoll, [this] { return stopping; });
  }
}

void BusFeed::Impl::update_raw_samples() {
  const std::uint32_t channel = json_channel(topic_index(transport::kRawSampleTopic));
  const bool wanted = server.wants(channel);
  if (wanted && !raw_samples) {
    auto sub = bus.subscribe<transport::RawSampleMsg>(
        [this, channel](const transport::RawSampleMsg& msg, const transport::ReceiveInfo& info) {
          if (!server.wants(channel)) return;
          server.post_channel_message(channel, to_json(msg).dump(),
                                      static_cast<std::uint64_t>(info.reception_timestamp_ns));
        });
    if (!sub.ok()) {
      logger->error("raw samples for a Foxglove client: {}", sub.status().message());
      return;
    }
    raw_samples = std::move(sub).value();
    logger->info("reading raw samples: a Foxglove client subscribed");
  } else if (!wanted && raw_samples) {
    raw_samples.reset();
    logger->info("no longer reading raw samples: no Foxglove client wants them");
  }
}

void BusFeed::Impl::update_verbatim() {
  const std::size_t raw = topic_index(transport::kRawSampleTopic);
  const bool wanted = server.wants(cdr_channel(raw));
  if (!wanted && raw_verbatim) {
    raw_verbatim.reset();
    raw_sink.reset();
    logger->info("no verbatim raw-sample reader: no Foxglove client wants one");
    return;
  }
  if (!wanted || raw_verbatim) return;
  auto created = recorder::DdsRecorder::create(raw_bus, {transport::kRawSampleTopic});
  if (!created.ok()) {
    logger->error("verbatim raw samples for a Foxglove client: {}", created.status().message());
    return;
  }
  auto reader = std::move(created).value();
  auto sink = std::make_unique<CdrSink>(server, std::vector<std::size_t>{raw});
  if (auto st = reader->start(*sink); !st.ok()) {
    logger->error("verbatim raw samples for a Foxglove client: {}", st.message());
    return;
  }
  raw_verbatim = std::move(reader);
  raw_sink = std::move(sink);
  logger->info("reading raw samples verbatim: a Foxglove client subscribed");
}

BusFeed::BusFeed(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BusFeed::~BusFeed() {
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  if (impl_->demand.joinable()) impl_->demand.join();
  impl_->raw_verbatim.reset();
  impl_->steady_verbatim.reset();
  impl_->raw_samples.reset();
  impl_->subscriptions.clear();
}

core::Result<std::unique_ptr<BusFeed>> BusFeed::start(transport::MessageBus& bus,
                                                      const transport::FastDdsBusConfig& raw_bus,
                                                      DashboardServer& server,
                                                      std::shared_ptr<spdlog::logger> logger) {
  auto impl = std::make_unique<Impl>(bus, raw_bus, server, std::move(logger));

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
  results.push_back(bus.subscribe<transport::MagCalibrationMsg>(
      [to_json_channel, calibration_json](const transport::MagCalibrationMsg& msg,
                                          const transport::ReceiveInfo& info) {
        to_json_channel(calibration_json, msg, info);
      }));
  for (auto& r : results) {
    if (!r.ok()) return r.status();
    impl->subscriptions.push_back(std::move(r).value());
  }

  // Every topic but the raw samples, verbatim, from the start.
  std::vector<std::string> steady_topics;
  std::vector<std::size_t> steady_index;
  const auto& topics = transport::fastdds_topics();
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (topics[i].topic == transport::kRawSampleTopic) continue;
    steady_topics.push_back(topics[i].topic);
    steady_index.push_back(i);
  }
  auto steady = recorder::DdsRecorder::create(raw_bus, steady_topics);
  if (!steady.ok()) return steady.status();
  impl->steady_verbatim = std::move(steady).value();
  impl->steady_sink = std::make_unique<CdrSink>(server, steady_index);
  if (auto st = impl->steady_verbatim->start(*impl->steady_sink); !st.ok()) return st;
  // The raw-sample reader's profiles are checked now, so a bad one stops the start, not the
  // first Foxglove subscription.
  if (auto probe = recorder::DdsRecorder::create(raw_bus, {transport::kRawSampleTopic});
      !probe.ok()) {
    return probe.status();
  }
  Impl* state = impl.get();
  impl->demand = std::thread([state] { state->follow_demand(); });
  return std::unique_ptr<BusFeed>(new BusFeed(std::move(impl)));
}

}  // namespace mwd::dashboard
