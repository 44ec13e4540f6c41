#include "mwd/transport/in_process_bus.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <utility>

namespace mwd::transport {
namespace {

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The subscriptions of one topic. Delivery runs under the topic's mutex, so a subscription's
// destructor (which takes the same mutex) waits for a running handler to return.
template <typename Msg>
struct Topic {
  std::recursive_mutex mutex;
  std::uint64_t next_id = 1;
  std::map<std::uint64_t, Handler<Msg>> handlers;

  void deliver(const Msg& message) {
    const std::lock_guard<std::recursive_mutex> lock(mutex);
    const std::int64_t now_ns = wall_clock_ns();
    const ReceiveInfo info{now_ns, now_ns};
    for (auto& [id, handler] : handlers) handler(message, info);
  }
};

}  // namespace

struct InProcessBus::State {
  Topic<RawSampleMsg> raw_samples;
  Topic<AttitudeMsg> attitudes;
  Topic<MagCalibrationMsg> calibrations;
  Topic<SurveyStationMsg> survey_stations;
  Topic<ServiceHealthMsg> health;
  Topic<RigDepthMsg> rig_depth;
  // The last calibration of each tool, replayed to late subscribers (TRANSIENT_LOCAL).
  std::map<std::string, MagCalibrationMsg> last_calibration;
  std::map<std::string, RigDepthMsg> last_depth;  // of each well, likewise
};

namespace {

template <typename Msg>
class TopicWriter final : public Writer<Msg> {
 public:
  TopicWriter(std::shared_ptr<InProcessBus::State> state, Topic<Msg>& topic,
              std::function<void(const Msg&)> on_write = {})
      : state_(std::move(state)), topic_(topic), on_write_(std::move(on_write)) {}

  core::Status write(const Msg& message) override {
    if (on_write_) on_write_(message);
    topic_.deliver(message);
    return {};
  }

  // Delivery is synchronous: everything written has been handled already.
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }

  int matched_readers() const override {
    const std::lock_guard<std::recursive_mutex> lock(topic_.mutex);
    return static_cast<int>(topic_.handlers.size());
  }

 private:
  std::shared_ptr<InProcessBus::State> state_;  // keeps topic_ alive
  Topic<Msg>& topic_;
  std::function<void(const Msg&)> on_write_;
};

template <typename Msg>
class TopicSubscription final : public Subscription {
 public:
  TopicSubscription(std::shared_ptr<InProcessBus::State> state, Topic<Msg>& topic, std::uint64_t id)
      : state_(std::move(state)), topic_(topic), id_(id) {}
  ~TopicSubscription() override {
    const std::lock_guard<std::recursive_mutex> lock(topic_.mutex);
    topic_.handlers.erase(id_);
  }

 private:
  std::shared_ptr<InProcessBus::State> state_;
  Topic<Msg>& topic_;
  std::uint64_t id_;
};

template <typename Msg>
std::unique_ptr<Subscription> add_handler(const std::shared_ptr<InProcessBus::State>& state,
                                          Topic<Msg>& topic, Handler<Msg> handler) {
  const std::lock_guard<std::recursive_mutex> lock(topic.mutex);
  const std::uint64_t id = topic.next_id++;
  topic.handlers.emplace(id, std::move(handler));
  return std::make_unique<TopicSubscription<Msg>>(state, topic, id);
}

}  // namespace

InProcessBus::InProcessBus() : state_(std::make_shared<State>()) {}
InProcessBus::~InProcessBus() = default;

core::Result<std::unique_ptr<Writer<RawSampleMsg>>> InProcessBus::raw_sample_writer() {
  return std::unique_ptr<Writer<RawSampleMsg>>(
      std::make_unique<TopicWriter<RawSampleMsg>>(state_, state_->raw_samples));
}

core::Result<std::unique_ptr<Writer<AttitudeMsg>>> InProcessBus::attitude_writer() {
  return std::unique_ptr<Writer<AttitudeMsg>>(
      std::make_unique<TopicWriter<AttitudeMsg>>(state_, state_->attitudes));
}

core::Result<std::unique_ptr<Writer<MagCalibrationMsg>>> InProcessBus::calibration_writer() {
  auto remember = [state = state_.get()](const MagCalibrationMsg& message) {
    const std::lock_guard<std::recursive_mutex> lock(state->calibrations.mutex);
    state->last_calibration[message.tool_id] = message;
  };
  return std::unique_ptr<Writer<MagCalibrationMsg>>(
      std::make_unique<TopicWriter<MagCalibrationMsg>>(state_, state_->calibrations, remember));
}

core::Result<std::unique_ptr<Writer<SurveyStationMsg>>> InProcessBus::survey_station_writer() {
  return std::unique_ptr<Writer<SurveyStationMsg>>(
      std::make_unique<TopicWriter<SurveyStationMsg>>(state_, state_->survey_stations));
}

core::Result<std::unique_ptr<Writer<ServiceHealthMsg>>> InProcessBus::health_writer() {
  return std::unique_ptr<Writer<ServiceHealthMsg>>(
      std::make_unique<TopicWriter<ServiceHealthMsg>>(state_, state_->health));
}

core::Result<std::unique_ptr<Writer<RigDepthMsg>>> InProcessBus::rig_depth_writer() {
  auto remember = [state = state_.get()](const RigDepthMsg& message) {
    const std::lock_guard<std::recursive_mutex> lock(state->rig_depth.mutex);
    state->last_depth[message.well_id] = message;
  };
  return std::unique_ptr<Writer<RigDepthMsg>>(
      std::make_unique<TopicWriter<RigDepthMsg>>(state_, state_->rig_depth, remember));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_raw_samples(
    Handler<RawSampleMsg> handler) {
  return add_handler(state_, state_->raw_samples, std::move(handler));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_attitude(
    Handler<AttitudeMsg> handler) {
  return add_handler(state_, state_->attitudes, std::move(handler));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_calibrations(
    Handler<MagCalibrationMsg> handler) {
  const std::lock_guard<std::recursive_mutex> lock(state_->calibrations.mutex);
  const std::int64_t now_ns = wall_clock_ns();
  for (const auto& [tool, calibration] : state_->last_calibration) {
    handler(calibration, ReceiveInfo{now_ns, now_ns});
  }
  return add_handler(state_, state_->calibrations, std::move(handler));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_survey_stations(
    Handler<SurveyStationMsg> handler) {
  return add_handler(state_, state_->survey_stations, std::move(handler));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_health(
    Handler<ServiceHealthMsg> handler) {
  return add_handler(state_, state_->health, std::move(handler));
}

core::Result<std::unique_ptr<Subscription>> InProcessBus::subscribe_rig_depth(
    Handler<RigDepthMsg> handler) {
  const std::lock_guard<std::recursive_mutex> lock(state_->rig_depth.mutex);
  const std::int64_t now_ns = wall_clock_ns();
  for (const auto& [well, depth] : state_->last_depth) handler(depth, ReceiveInfo{now_ns, now_ns});
  return add_handler(state_, state_->rig_depth, std::move(handler));
}

}  // namespace mwd::transport
