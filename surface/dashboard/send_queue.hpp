#pragma once
// A client's outgoing messages, bounded: when it is full the oldest message goes (a display
// wants the newest values, not a backlog) and the drop is counted. Messages are shared between
// clients, built once per tick. Single-threaded; nothing here fails.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace mwd::dashboard {

struct OutgoingMessage {
  std::shared_ptr<const std::string> bytes;
  bool binary = false;
};

class SendQueue {
 public:
  explicit SendQueue(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

  void push(OutgoingMessage message) {
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(std::move(message));
  }
  bool empty() const { return queue_.empty(); }
  std::size_t size() const { return queue_.size(); }
  OutgoingMessage pop() {
    OutgoingMessage front = std::move(queue_.front());
    queue_.pop_front();
    return front;
  }
  std::uint64_t dropped() const { return dropped_; }

 private:
  std::size_t capacity_;
  std::deque<OutgoingMessage> queue_;
  std::uint64_t dropped_ = 0;
};

}  // namespace mwd::dashboard
