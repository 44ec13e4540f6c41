#pragma once
// Transport seams: the services publish and subscribe through these small interfaces and
// never see the backend (Fast DDS, the CAN output, an in-process bus in unit tests).
//
// The seam is generic over the message type: `bus.writer<AttitudeMsg>()`,
// `bus.subscribe<RawSampleMsg>(handler)`. A backend implements, per message it carries, a
// Publisher<Msg> (it can write that topic) and/or a Subscriber<Msg> (it can read it), and
// registers them once in its constructor; nothing else. Asking a bus for a topic or direction it
// does not carry fails with kInvalidArgument, naming the bus, the topic and the direction, so a
// service learns at start (where it makes its endpoints) that it was given the wrong bus.
//
// Delivery: a handler is called on a backend thread, one message at a time per subscription;
// it must not block for long. Destroying a Subscription stops its deliveries (the destructor
// waits for a running handler to return).

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <utility>

#include "mwd/base/status.hpp"
#include "mwd/messages/topics.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::transport {

// A writer's identity on the bus (Fast DDS: its GUID); all zeros where the backend has none.
// Which of two solvers a sample came from, on a rig with a hot standby.
using WriterId = std::array<std::uint8_t, 16>;
std::string to_string(const WriterId& id);  // hex, e.g. "010f...|00000103"

template <typename Msg>
class Writer {
 public:
  virtual ~Writer() = default;
  // Fails (kIoError) when the backend could not take the message.
  virtual base::Status write(const Msg& message) = 0;
  // Readers of this topic matched now. A volatile reader only gets what is written after it
  // matched: a publisher that must not lose its first messages waits for one.
  virtual int matched_readers() const = 0;
  // Waits until every matched reliable reader has acknowledged what was written, so a
  // publisher that is about to exit does not take its last messages with it. False on timeout.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
  // This writer's identity, as its readers see it in ReceiveInfo::writer.
  virtual WriterId id() const { return {}; }
  // This writer writes no more of the instance (tool) of `key`'s key field; the other fields do
  // not matter. The backend frees what it kept of it and its readers learn that it is gone
  // (Fast DDS: at the writer's next renewal, docs/RIG.md), so a process that has served
  // thousands of tools holds only those still active. Fails (kIoError) when the backend could
  // not do it. Default: a backend that keeps no instances.
  virtual base::Status unregister_instance(const Msg& key) {
    (void)key;
    return {};
  }
};

struct ReceiveInfo {
  std::int64_t source_timestamp_ns = 0;     // the writer's time of writing
  std::int64_t reception_timestamp_ns = 0;  // this reader's time of arrival
  WriterId writer{};                        // the writer that wrote it
};

template <typename Msg>
using Handler = std::function<void(const Msg&, const ReceiveInfo&)>;

class Subscription {
 public:
  virtual ~Subscription() = default;
  // Writers this subscription is matched with now; -1 where the backend cannot tell (it
  // delivers from the start). A durable reader gets the kept history once it has matched.
  virtual int matched_writers() const { return -1; }
};

// The key of a message's instance: its tool, or the service of a health report, or the well of a
// rig depth.
template <typename Msg>
const std::string& instance_key(const Msg& message) {
  return message.tool_id;
}
inline const std::string& instance_key(const ServiceHealthMsg& message) {
  return message.service;
}
inline const std::string& instance_key(const RigDepthMsg& message) {
  return message.well_id;
}

// An allow-list of keys for a subscription: a sample of another key never reaches the handler
// and (Fast DDS) never takes an instance of the reader, so a writer flooding keys cannot fill
// the reader's instance limit and lock the allowed ones out. Each refused sample is passed to
// `rejected` (its key), on a backend thread, so it can be counted; it must not block.
struct KeyFilter {
  std::set<std::string> accepted;
  std::function<void(const std::string& key)> rejected;
};

// One topic a backend can write: it makes writers of it. Fails with a Status that says why (a
// missing QoS profile, a device that cannot be reached).
template <typename Msg>
class Publisher {
 public:
  virtual ~Publisher() = default;
  virtual base::Result<std::unique_ptr<Writer<Msg>>> make_writer() = 0;
};

// One topic a backend can read: it makes subscriptions to it.
template <typename Msg>
class Subscriber {
 public:
  virtual ~Subscriber() = default;
  virtual base::Result<std::unique_ptr<Subscription>> subscribe(Handler<Msg> handler) = 0;
  // As subscribe, with only `filter.accepted` keys delivered. Default: filtered above the
  // handler, for backends that keep no instances.
  virtual base::Result<std::unique_ptr<Subscription>> subscribe_filtered(Handler<Msg> handler,
                                                                         KeyFilter filter) {
    return subscribe([handler = std::move(handler), filter = std::move(filter)](
                         const Msg& message, const ReceiveInfo& info) {
      if (filter.accepted.count(instance_key(message)) != 0) {
        handler(message, info);
      } else if (filter.rejected) {
        filter.rejected(instance_key(message));
      }
    });
  }
};

// The topic names, for code that still names them through the transport.
using messages::kAttitudeHistoryTopic;
using messages::kAttitudeTopic;
using messages::kCalibrationTopic;
using messages::kHealthTopic;
using messages::kRawSampleTopic;
using messages::kRigDepthTopic;
using messages::kSurveyStationTopic;
using messages::TopicOf;

// One endpoint factory per process: the topics and directions its backend registered.
class MessageBus {
 public:
  virtual ~MessageBus() = default;
  MessageBus(const MessageBus&) = delete;
  MessageBus& operator=(const MessageBus&) = delete;

  // Shown in errors: "the Fast DDS bus", "the CAN output", ...
  const std::string& name() const { return name_; }

  template <typename Msg>
  bool publishes() const {
    return std::get<Publisher<Msg>*>(publishers_) != nullptr;
  }
  template <typename Msg>
  bool subscribes() const {
    return std::get<Subscriber<Msg>*>(subscribers_) != nullptr;
  }

  template <typename Msg>
  base::Result<std::unique_ptr<Writer<Msg>>> writer() {
    Publisher<Msg>* publisher = std::get<Publisher<Msg>*>(publishers_);
    if (publisher == nullptr) return not_carried(TopicOf<Msg>::kName, "write");
    return publisher->make_writer();
  }

  template <typename Msg>
  base::Result<std::unique_ptr<Subscription>> subscribe(Handler<Msg> handler) {
    Subscriber<Msg>* subscriber = std::get<Subscriber<Msg>*>(subscribers_);
    if (subscriber == nullptr) return not_carried(TopicOf<Msg>::kName, "read");
    return subscriber->subscribe(std::move(handler));
  }
  template <typename Msg>
  base::Result<std::unique_ptr<Subscription>> subscribe(Handler<Msg> handler, KeyFilter filter) {
    Subscriber<Msg>* subscriber = std::get<Subscriber<Msg>*>(subscribers_);
    if (subscriber == nullptr) return not_carried(TopicOf<Msg>::kName, "read");
    return subscriber->subscribe_filtered(std::move(handler), std::move(filter));
  }

  // The solver's kept attitude history (kAttitudeHistoryTopic): the solver writes every
  // attitude there too; a reader subscribes only to catch up, and drops the subscription after.
  bool carries_attitude_history() const { return history_publisher_ != nullptr; }
  base::Result<std::unique_ptr<Writer<AttitudeMsg>>> attitude_history_writer() {
    if (history_publisher_ == nullptr) return not_carried(kAttitudeHistoryTopic, "write");
    return history_publisher_->make_writer();
  }
  base::Result<std::unique_ptr<Subscription>> subscribe_attitude_history(
      Handler<AttitudeMsg> handler) {
    if (history_subscriber_ == nullptr) return not_carried(kAttitudeHistoryTopic, "read");
    return history_subscriber_->subscribe(std::move(handler));
  }

 protected:
  explicit MessageBus(std::string name) : name_(std::move(name)) {}

  // A backend registers what it carries, once, in its constructor; the objects live as long as
  // the backend.
  template <typename Msg>
  void add_publisher(Publisher<Msg>& publisher) {
    std::get<Publisher<Msg>*>(publishers_) = &publisher;
  }
  template <typename Msg>
  void add_subscriber(Subscriber<Msg>& subscriber) {
    std::get<Subscriber<Msg>*>(subscribers_) = &subscriber;
  }
  void add_attitude_history(Publisher<AttitudeMsg>& publisher,
                            Subscriber<AttitudeMsg>& subscriber) {
    history_publisher_ = &publisher;
    history_subscriber_ = &subscriber;
  }

 private:
  template <typename Msg>
  using PublisherSlot = Publisher<Msg>*;
  template <typename Msg>
  using SubscriberSlot = Subscriber<Msg>*;

  base::Status not_carried(const char* topic, const char* direction) const {
    return {base::StatusCode::kInvalidArgument,
            name_ + " does not " + direction + " topic " + topic};
  }

  std::string name_;
  messages::ForEachMessage<PublisherSlot> publishers_{};
  messages::ForEachMessage<SubscriberSlot> subscribers_{};
  Publisher<AttitudeMsg>* history_publisher_ = nullptr;
  Subscriber<AttitudeMsg>* history_subscriber_ = nullptr;
};

}  // namespace mwd::transport
