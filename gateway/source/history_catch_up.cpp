#include "mwd/gateway/history_catch_up.hpp"

#include <utility>

namespace mwd::gateway {

HistoryCatchUp::HistoryCatchUp(transport::MessageBus& bus,
                               transport::Handler<transport::AttitudeMsg> handler, Options options,
                               std::shared_ptr<spdlog::logger> logger)
    : bus_(bus),
      handler_(std::move(handler)),
      options_(options),
      logger_(std::move(logger)),
      thread_([this] { run(); }) {}

HistoryCatchUp::~HistoryCatchUp() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool HistoryCatchUp::observe(const std::string& tool_id, const transport::WriterId& writer,
                             std::uint64_t sequence, std::int64_t source_timestamp_ns) {
  std::unique_lock<std::mutex> seen_lock(seen_mutex_);
  const bool unseen_writer = writers_.size() < kMaxWriters && writers_.insert(writer).second;
  auto it = tools_.find(tool_id);
  if (it == tools_.end()) {
    if (tools_.size() < kMaxTools)
      tools_.emplace(tool_id, Seen{writer, sequence, source_timestamp_ns});
    seen_lock.unlock();
    // A writer seen before: this reader has had its attitudes since before this tool's first
    // one (or the start's catch-up had them). A new one (a solver that joined later) may have
    // written some before this reader matched it; a catch-up going on covers it.
    return unseen_writer && request(true);
  }
  Seen& seen = it->second;
  const bool new_writer = seen.writer != writer;
  const bool gap = !new_writer && sequence > seen.sequence + 1;
  seen.writer = writer;
  seen.sequence = sequence;  // a smaller one: the tool's numbering started again
  seen.source_ns = source_timestamp_ns;
  seen_lock.unlock();
  if (new_writer) {
    ++owner_changes_;
    logger_->info("tool '{}': attitudes now from writer {}; reading the kept history", tool_id,
                  transport::to_string(writer));
    request(false);
    return true;
  }
  if (gap) {
    ++live_gaps_;
    logger_->info("tool '{}': live attitudes jumped to sequence {}; reading the kept history",
                  tool_id, sequence);
    request(false);
    return true;
  }
  return false;
}

bool HistoryCatchUp::request(bool unless_active) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (unless_active && (active_ || requested_)) return false;
    requested_ = true;
  }
  wake_.notify_all();
  return true;
}

void HistoryCatchUp::on_history(const transport::AttitudeMsg& attitude,
                                const transport::ReceiveInfo& info) {
  handler_(attitude, info);
  bool caught_up = false;
  {
    const std::lock_guard<std::mutex> lock(seen_mutex_);
    if (!history_since_) history_since_ = std::chrono::steady_clock::now();
    const auto it = tools_.find(attitude.tool_id);
    if (it != tools_.end() && info.source_timestamp_ns >= it->second.source_ns) {
      caught_up = caught_up_.insert(info.writer).second;
    }
  }
  if (caught_up) wake_.notify_all();
}

void HistoryCatchUp::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || requested_; });
    if (stop_) return;
    requested_ = false;
    active_ = true;
    lock.unlock();
    // A durable reader of the history topic: the writers' kept history arrives on matching.
    {
      const std::lock_guard<std::mutex> seen_lock(seen_mutex_);
      caught_up_.clear();
      history_since_.reset();
    }
    auto subscribed = bus_.subscribe_attitude_history(
        [this](const transport::AttitudeMsg& attitude, const transport::ReceiveInfo& info) {
          on_history(attitude, info);
        });
    lock.lock();
    if (!subscribed.ok()) {
      active_ = false;
      logger_->error("cannot read the kept attitude history: {}", subscribed.status().message());
      continue;
    }
    std::unique_ptr<transport::Subscription> subscription = std::move(subscribed).value();
    ++catch_ups_;
    // Held from its matching on: a restarted gateway may be matched only after the dead one's
    // lease, seconds after it started.
    const auto matched = [&] { return stop_ || subscription->matched_writers() != 0; };
    const auto give_up = std::chrono::steady_clock::now() + options_.match_timeout;
    while (!matched() && std::chrono::steady_clock::now() < give_up) {
      wake_.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop_; });
    }
    const auto all_caught_up = [&] {
      const int writers = subscription->matched_writers();
      const std::lock_guard<std::mutex> seen_lock(seen_mutex_);
      return writers > 0 && caught_up_.size() >= static_cast<std::size_t>(writers);
    };
    // The hold runs from the first sample of the history: the reader may count as matched
    // seconds before the solver sends (a restarted gateway within the dead one's lease).
    const auto no_history_until = std::chrono::steady_clock::now() + options_.match_timeout;
    const auto held_long_enough = [&] {
      const auto now = std::chrono::steady_clock::now();
      const std::lock_guard<std::mutex> seen_lock(seen_mutex_);
      return history_since_ ? now >= *history_since_ + options_.hold : now >= no_history_until;
    };
    while (!stop_ && !all_caught_up() && !held_long_enough()) {
      wake_.wait_for(lock, std::chrono::milliseconds(20), [this] { return stop_; });
    }
    lock.unlock();
    subscription.reset();  // waits for a running delivery
    lock.lock();
    active_ = false;
    if (stop_) return;
  }
}

}  // namespace mwd::gateway
