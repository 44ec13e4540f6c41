#include "mwd/gateway/owner_catch_up.hpp"

#include <utility>

namespace mwd::gateway {

OwnerCatchUp::OwnerCatchUp(transport::MessageBus& bus,
                           transport::Handler<transport::AttitudeMsg> handler,
                           std::chrono::milliseconds hold, std::shared_ptr<spdlog::logger> logger)
    : bus_(bus),
      handler_(std::move(handler)),
      hold_(hold),
      logger_(std::move(logger)),
      thread_([this] { run(); }) {}

OwnerCatchUp::~OwnerCatchUp() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool OwnerCatchUp::observe(const std::string& tool_id, const transport::WriterId& writer) {
  auto it = writers_.find(tool_id);
  if (it == writers_.end()) {
    if (writers_.size() < kMaxTools) writers_.emplace(tool_id, writer);
    return false;  // the first owner seen: the subscription's own history covers it
  }
  if (it->second == writer) return false;
  it->second = writer;
  ++owner_changes_;
  logger_->info("tool '{}': attitudes now from writer {}; reading its kept history", tool_id,
                transport::to_string(writer));
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  wake_.notify_all();
  return true;
}

void OwnerCatchUp::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || requested_; });
    if (stop_) return;
    requested_ = false;
    lock.unlock();
    // A new reader of the topic: its durable profile brings the owner's kept history.
    auto subscribed = bus_.subscribe<transport::AttitudeMsg>(handler_);
    lock.lock();
    if (!subscribed.ok()) {
      logger_->error("cannot read the new owner's attitude history: {}",
                     subscribed.status().message());
      continue;
    }
    std::unique_ptr<transport::Subscription> subscription = std::move(subscribed).value();
    ++catch_ups_;
    wake_.wait_for(lock, hold_, [this] { return stop_; });
    lock.unlock();
    subscription.reset();  // waits for a running delivery
    lock.lock();
    if (stop_) return;
  }
}

}  // namespace mwd::gateway
