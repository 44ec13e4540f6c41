#include "mwd/transport/in_process_bus.hpp"

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "mwd/base/clock.hpp"

namespace mwd::transport {
namespace {

// What a durable topic replays to a late subscriber: the last message of each key.
template <typename Msg>
struct Durability {
  static constexpr bool kDurable = false;
};
template <>
struct Durability<MagCalibrationMsg> {
  static constexpr bool kDurable = true;  // the last calibration of each tool
  static const std::string& key(const MagCalibrationMsg& m) { return m.tool_id; }
};
template <>
struct Durability<RigDepthMsg> {
  static constexpr bool kDurable = true;  // the last depth of each well
  static const std::string& key(const RigDepthMsg& m) { return m.well_id; }
};

}  // namespace

// One topic: its subscriptions and, when durable, its last message of each key. Delivery runs
// under the topic's mutex, so a subscription's destructor (which takes the same mutex) waits for
// a running handler to return; recursive, because a handler may write to the topic it reads.
// Shared with the endpoints, which may outlive the bus.
template <typename Msg>
class InProcessTopic final : public Publisher<Msg>,
                             public Subscriber<Msg>,
                             public std::enable_shared_from_this<InProcessTopic<Msg>> {
 public:
  base::Result<std::unique_ptr<Writer<Msg>>> make_writer() override {
    return std::unique_ptr<Writer<Msg>>(std::make_unique<TopicWriter>(this->shared_from_this()));
  }

  base::Result<std::unique_ptr<Subscription>> subscribe(Handler<Msg> handler) override {
    const std::lock_guard<std::recursive_mutex> lock(mutex_);
    const std::int64_t now_ns = base::wall_clock_ns();
    for (const auto& [key, message] : last_) handler(message, ReceiveInfo{now_ns, now_ns, {}});
    const std::uint64_t id = next_id_++;
    handlers_.emplace(id, std::move(handler));
    return std::unique_ptr<Subscription>(
        std::make_unique<TopicSubscription>(this->shared_from_this(), id));
  }

 private:
  class TopicWriter final : public Writer<Msg> {
   public:
    explicit TopicWriter(std::shared_ptr<InProcessTopic> topic) : topic_(std::move(topic)) {}
    base::Status write(const Msg& message) override {
      topic_->deliver(message);
      return {};
    }
    // Delivery is synchronous: everything written has been handled already.
    bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }
    int matched_readers() const override {
      const std::lock_guard<std::recursive_mutex> lock(topic_->mutex_);
      return static_cast<int>(topic_->handlers_.size());
    }
    // As a durable DDS topic: a late subscriber gets nothing of an unregistered instance.
    base::Status unregister_instance(const Msg& key) override {
      const std::lock_guard<std::recursive_mutex> lock(topic_->mutex_);
      if constexpr (Durability<Msg>::kDurable) topic_->last_.erase(Durability<Msg>::key(key));
      return {};
    }

   private:
    std::shared_ptr<InProcessTopic> topic_;
  };

  class TopicSubscription final : public Subscription {
   public:
    TopicSubscription(std::shared_ptr<InProcessTopic> topic, std::uint64_t id)
        : topic_(std::move(topic)), id_(id) {}
    ~TopicSubscription() override {
      const std::lock_guard<std::recursive_mutex> lock(topic_->mutex_);
      topic_->handlers_.erase(id_);
    }
    TopicSubscription(const TopicSubscription&) = delete;
    TopicSubscription& operator=(const TopicSubscription&) = delete;

   private:
    std::shared_ptr<InProcessTopic> topic_;
    std::uint64_t id_;
  };

  void deliver(const Msg& message) {
    const std::lock_guard<std::recursive_mutex> lock(mutex_);
    if constexpr (Durability<Msg>::kDurable) last_[Durability<Msg>::key(message)] = message;
    const std::int64_t now_ns = base::wall_clock_ns();
    const ReceiveInfo info{now_ns, now_ns, {}};
    for (auto& [id, handler] : handlers_) handler(message, info);
  }

  mutable std::recursive_mutex mutex_;
  std::uint64_t next_id_ = 1;
  std::map<std::uint64_t, Handler<Msg>> handlers_;
  std::map<std::string, Msg> last_;  // durable topics only
};

template <typename Msg>
void InProcessBus::carry(std::shared_ptr<InProcessTopic<Msg>>& topic) {
  topic = std::make_shared<InProcessTopic<Msg>>();
  add_publisher<Msg>(*topic);
  add_subscriber<Msg>(*topic);
}

InProcessBus::InProcessBus() : MessageBus("the in-process bus") {
  std::apply([this](auto&... topic) { (carry(topic), ...); }, topics_);
  attitude_history_ = std::make_shared<InProcessTopic<AttitudeMsg>>();
  add_attitude_history(*attitude_history_, *attitude_history_);
}

InProcessBus::~InProcessBus() = default;

}  // namespace mwd::transport
