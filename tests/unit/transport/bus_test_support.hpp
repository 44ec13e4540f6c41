#pragma once
// Waiting for deliveries in bus tests: every wait is on an event (a delivery), bounded by a
// generous timeout; nothing assumes how long discovery takes.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "mwd/transport/message_bus.hpp"

namespace mwd::transport::test {

inline constexpr std::chrono::seconds kTimeout{10};

template <typename Msg>
const std::string& key_of(const Msg& message) {
  return message.tool_id;
}
inline const std::string& key_of(const ServiceHealthMsg& message) {
  return message.service;
}
inline const std::string& key_of(const RigDepthMsg& message) {
  return message.well_id;
}

template <typename Msg>
struct Received {
  Msg message;
  ReceiveInfo info;
};

// Collects the deliveries whose key starts with `prefix` (tests may share a domain).
template <typename Msg>
class Inbox {
 public:
  explicit Inbox(std::string prefix) : prefix_(std::move(prefix)) {}

  Handler<Msg> handler() {
    return [this](const Msg& message, const ReceiveInfo& info) {
      if (key_of(message).rfind(prefix_, 0) != 0) return;
      const std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back({message, info});
      changed_.notify_all();
    };
  }

  // Waits until pred(deliveries so far) holds; false when the timeout passed first.
  template <typename Pred>
  bool wait_until(Pred pred, std::chrono::milliseconds timeout = kTimeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return pred(received_); });
  }

  bool wait_for_key(const std::string& key, std::chrono::milliseconds timeout = kTimeout) {
    return wait_until([&](const auto& all) { return count_key(all, key) > 0; }, timeout);
  }

  std::vector<Received<Msg>> all() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

  static std::size_t count_key(const std::vector<Received<Msg>>& all, const std::string& key) {
    std::size_t count = 0;
    for (const auto& r : all) count += key_of(r.message) == key ? 1 : 0;
    return count;
  }

 private:
  std::string prefix_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Received<Msg>> received_;
};

// Writes `probe` until the inbox sees it: the writer has then matched the reader, and later
// writes are delivered (RELIABLE). Volatile topics need this; there is no "matched" API.
template <typename Msg>
bool write_until_matched(Writer<Msg>& writer, Inbox<Msg>& inbox, const Msg& probe) {
  const auto deadline = std::chrono::steady_clock::now() + kTimeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (!writer.write(probe).ok()) return false;
    if (inbox.wait_for_key(key_of(probe), std::chrono::milliseconds(100))) return true;
  }
  return false;
}

}  // namespace mwd::transport::test
