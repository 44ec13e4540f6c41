#pragma once
// Re-reads the attitude history of a solver that has just become a tool's owner.
//
// On a rig with a hot-standby solver (exclusive ownership, docs/RIG.md) a reader takes each
// tool's attitudes from one solver. When the primary dies, the reader hears nothing of it for
// the liveliness lease (50 ms) and meanwhile drops the standby's attitudes of that time: they
// are not the owner's, and DDS does not send them again. The standby keeps them in its
// TRANSIENT_LOCAL history (500 per tool), so on an owner change this asks for it with a
// second, short-lived subscription; the log store keeps a solution delivered twice once.
//
// observe() is called from the attitude callback; it notes the writer of each tool and, when
// the writer of a tool changes, wakes a thread that subscribes with `handler`, keeps that
// subscription for `hold` (the history arrives at once) and drops it. A change during a
// catch-up makes another one after it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/transport/message_bus.hpp"

namespace mwd::gateway {

class OwnerCatchUp {
 public:
  // bus must outlive this; handler gets the history (on a bus thread).
  OwnerCatchUp(transport::MessageBus& bus, transport::Handler<transport::AttitudeMsg> handler,
               std::chrono::milliseconds hold, std::shared_ptr<spdlog::logger> logger);
  ~OwnerCatchUp();  // stops the thread and drops a catch-up subscription
  OwnerCatchUp(const OwnerCatchUp&) = delete;
  OwnerCatchUp& operator=(const OwnerCatchUp&) = delete;

  // The writer of an attitude of this tool; true when it is not the tool's previous writer
  // (a catch-up is then asked for). Tools beyond kMaxTools are not followed.
  bool observe(const std::string& tool_id, const transport::WriterId& writer);

  std::uint64_t owner_changes() const { return owner_changes_.load(); }
  std::uint64_t catch_ups() const { return catch_ups_.load(); }

  static constexpr std::size_t kMaxTools = 1000;

 private:
  void run();

  transport::MessageBus& bus_;
  transport::Handler<transport::AttitudeMsg> handler_;
  const std::chrono::milliseconds hold_;
  std::shared_ptr<spdlog::logger> logger_;
  std::map<std::string, transport::WriterId> writers_;  // the observing callback's only
  std::mutex mutex_;
  std::condition_variable wake_;
  bool requested_ = false;
  bool stop_ = false;
  std::atomic<std::uint64_t> owner_changes_{0};
  std::atomic<std::uint64_t> catch_ups_{0};
  std::thread thread_;  // last: starts once the rest is in place
};

}  // namespace mwd::gateway
