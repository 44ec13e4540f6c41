#pragma once
// The chaos run's independent witness: a DDS participant in the test process, never killed,
// reading mwd/attitude and mwd/survey_station reliably with the recorder's KEEP_ALL,
// TRANSIENT_LOCAL readers (so nothing it was sent is overwritten before it is taken, and each
// restarted solver's kept history reaches it too), and mwd/rig_depth to see the depth service
// come back. What it received is the truth the log store is checked against.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::test {

// A logged solution's identity: the log store's unique key (tool, sequence, sample time). A
// restarted acquisition numbers its samples from 0 again with the same scenario times, so the
// same key means the same sample.
using AttitudeKey = std::tuple<std::string, std::uint64_t, std::int64_t>;
// A survey station's identity: the log store's unique key (tool, first and last sample time).
using StationKey = std::tuple<std::string, std::int64_t, std::int64_t>;

inline AttitudeKey key_of(const messages::AttitudeMsg& a) {
  return {a.tool_id, a.sequence, a.t_sample_ns};
}
inline StationKey key_of(const messages::SurveyStationMsg& s) {
  return {s.tool_id, s.t_first_ns, s.t_last_ns};
}

class ChaosObserver {
 public:
  // Empty on success, else why the observer could not start.
  std::string start(int domain_id, const std::string& qos_file) {
    transport::FastDdsBusConfig config;
    config.domain_id = domain_id;
    config.qos_file = qos_file;
    config.participant_name = "chaos-observer";
    config.reader_profiles[transport::kAttitudeTopic] = "mwd/attitude.recorder.reader";
    config.reader_profiles[transport::kSurveyStationTopic] = "mwd/survey_station.recorder.reader";
    auto bus = transport::make_fastdds_bus(config);
    if (!bus.ok()) return bus.status().message();
    bus_ = std::move(bus).value();
    auto attitudes = bus_->subscribe<transport::AttitudeMsg>(
        [this](const transport::AttitudeMsg& msg, const transport::ReceiveInfo& info) {
          const std::lock_guard<std::mutex> lock(mutex_);
          ++attitude_receipts_;
          // The first copy: re-deliveries are equal.
          if (attitudes_.emplace(key_of(msg), msg).second) arrivals_.push_back(key_of(msg));
          source_times_.insert(info.source_timestamp_ns);
        });
    if (!attitudes.ok()) return attitudes.status().message();
    auto stations = bus_->subscribe<transport::SurveyStationMsg>(
        [this](const transport::SurveyStationMsg& msg, const transport::ReceiveInfo& info) {
          const std::lock_guard<std::mutex> lock(mutex_);
          if (stations_.emplace(key_of(msg), msg).second) {
            station_arrivals_.emplace(key_of(msg), std::chrono::steady_clock::now());
          }
          source_times_.insert(info.source_timestamp_ns);
        });
    if (!stations.ok()) return stations.status().message();
    auto depths = bus_->subscribe<transport::RigDepthMsg>(
        [this](const transport::RigDepthMsg&, const transport::ReceiveInfo&) {
          const std::lock_guard<std::mutex> lock(mutex_);
          ++depth_receipts_;
        });
    if (!depths.ok()) return depths.status().message();
    subscriptions_.push_back(std::move(attitudes).value());
    subscriptions_.push_back(std::move(stations).value());
    subscriptions_.push_back(std::move(depths).value());
    return {};
  }
  void stop() {
    subscriptions_.clear();
    bus_.reset();
  }

  std::uint64_t attitude_receipts() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return attitude_receipts_;
  }
  std::uint64_t depth_receipts() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return depth_receipts_;
  }
  std::map<AttitudeKey, messages::AttitudeMsg> attitudes() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return attitudes_;
  }
  std::set<AttitudeKey> attitude_keys() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::set<AttitudeKey> keys;
    for (const auto& entry : attitudes_) keys.insert(keys.end(), entry.first);
    return keys;
  }
  // The attitudes first received since the call that returned `cursor` (0: all), in order of
  // arrival; cursor moves on. A long run checks what is new, not everything again.
  std::vector<AttitudeKey> attitude_keys_since(std::size_t& cursor) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::vector<AttitudeKey> out(arrivals_.begin() + static_cast<std::ptrdiff_t>(cursor),
                                 arrivals_.end());
    cursor = arrivals_.size();
    return out;
  }
  std::map<StationKey, messages::SurveyStationMsg> stations() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return stations_;
  }
  std::map<StationKey, std::chrono::steady_clock::time_point> station_arrivals() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return station_arrivals_;
  }
  // The writers' source timestamps of everything received: a recorded message's publish time
  // must be one of them.
  std::set<std::int64_t> source_times() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return source_times_;
  }

 private:
  std::unique_ptr<transport::MessageBus> bus_;
  std::vector<std::unique_ptr<transport::Subscription>> subscriptions_;
  mutable std::mutex mutex_;
  std::uint64_t attitude_receipts_ = 0;
  std::uint64_t depth_receipts_ = 0;
  std::map<AttitudeKey, messages::AttitudeMsg> attitudes_;
  std::vector<AttitudeKey> arrivals_;  // the keys of attitudes_, in order of arrival
  std::map<StationKey, messages::SurveyStationMsg> stations_;
  std::map<StationKey, std::chrono::steady_clock::time_point> station_arrivals_;
  std::set<std::int64_t> source_times_;
};

}  // namespace mwd::test
