#pragma once
// Reads the solver's kept attitude history when the gateway may have missed attitudes.
//
// The live attitude topic keeps little (its writer's history is what reliable delivery repairs
// from); the solver keeps its last 500 solutions per tool on a topic of their own
// (kAttitudeHistoryTopic), which nobody reads in steady state, so the deep history costs the
// live path nothing. This reads that topic, with a short-lived durable subscription, when
// attitudes may have been missed:
// - at start: a late or restarted gateway (what it had taken but not committed when it died
//   is in the history: "commit before acknowledge" in docs/RIG.md);
// - when a tool's sequence jumps on the live topic (a cut cable, a lost lease, a live writer
//   whose kept samples ran out before the reader had them);
// - when attitudes first come from a writer not seen before, outside a catch-up (a solver that
//   joined later);
// - when a tool's attitudes come from another writer: a restarted solver (its first ones may
//   precede the live reader's matching), or on a rig with a hot-standby solver an owner change
//   (the live reader dropped the new owner's attitudes while the dead one still counted as
//   alive).
// The log store keeps a solution delivered twice once.
//
// observe() is called from the attitude callback. A thread subscribes with `handler`, waits
// until the subscription has matched a writer (at most `match_timeout`), and keeps it until
// every matched writer has caught up, at most `hold` from the history's first sample (at most
// `match_timeout` more when none comes): a writer has when the history gives a
// sample of a tool written no earlier than the newest live one of that tool (the solver writes
// each solution live, then to its history, on one clock; a writer delivers in order, so all it
// kept before that sample has arrived). Source times, not sequences: a restarted acquisition
// numbers from 0 again, and the history still holds the higher numbers of before. Then it drops it,
// and the live path is back to one reader. A request during a catch-up makes another one after it,
// except for a tool first seen then (that catch-up covers it).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/transport/message_bus.hpp"

namespace mwd::gateway {

class HistoryCatchUp {
 public:
  struct Options {
    std::chrono::milliseconds hold{3000};
    std::chrono::milliseconds match_timeout{10000};
  };

  // bus must outlive this; handler gets the history (on a bus thread). Asks for the start's
  // catch-up at once.
  HistoryCatchUp(transport::MessageBus& bus, transport::Handler<transport::AttitudeMsg> handler,
                 Options options, std::shared_ptr<spdlog::logger> logger);
  ~HistoryCatchUp();  // stops the thread and drops a catch-up subscription
  HistoryCatchUp(const HistoryCatchUp&) = delete;
  HistoryCatchUp& operator=(const HistoryCatchUp&) = delete;

  // A live attitude of this tool; true when it asked for a catch-up. Tools beyond kMaxTools are
  // not followed.
  bool observe(const std::string& tool_id, const transport::WriterId& writer,
               std::uint64_t sequence, std::int64_t source_timestamp_ns);

  std::uint64_t owner_changes() const { return owner_changes_.load(); }
  std::uint64_t live_gaps() const { return live_gaps_.load(); }
  std::uint64_t catch_ups() const { return catch_ups_.load(); }

  static constexpr std::size_t kMaxTools = 1000;
  static constexpr std::size_t kMaxWriters = 64;

 private:
  struct Seen {
    transport::WriterId writer;
    std::uint64_t sequence;
    std::int64_t source_ns;  // the newest live one's writing time
  };
  bool request(bool unless_active);
  void on_history(const transport::AttitudeMsg& attitude, const transport::ReceiveInfo& info);
  void run();

  transport::MessageBus& bus_;
  transport::Handler<transport::AttitudeMsg> handler_;
  const Options options_;
  std::shared_ptr<spdlog::logger> logger_;
  std::mutex seen_mutex_;  // the live callback's and the history's
  std::map<std::string, Seen> tools_;
  std::set<transport::WriterId> writers_;    // every writer the live reader had attitudes from
  std::set<transport::WriterId> caught_up_;  // writers of this catch-up whose history is in
  std::optional<std::chrono::steady_clock::time_point> history_since_;  // its first sample
  std::mutex mutex_;
  std::condition_variable wake_;
  bool requested_ = true;  // the start's catch-up
  bool active_ = false;
  bool stop_ = false;
  std::atomic<std::uint64_t> owner_changes_{0};
  std::atomic<std::uint64_t> live_gaps_{0};
  std::atomic<std::uint64_t> catch_ups_{0};
  std::thread thread_;  // last: starts once the rest is in place
};

}  // namespace mwd::gateway
