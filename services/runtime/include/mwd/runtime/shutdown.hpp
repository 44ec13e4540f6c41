#pragma once
// Clean shutdown on SIGINT and SIGTERM: the signals are blocked in every thread and taken by
// one waiting thread, so no handler runs in the middle of a DDS callback.

#include <atomic>
#include <chrono>

namespace mwd::runtime {

class ShutdownSignal {
 public:
  // Call in main() before any thread starts, so that every thread inherits the blocked mask.
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  // True once SIGINT or SIGTERM arrived (or request_stop was called).
  bool stop_requested() const { return stop_.load(); }
  // Waits up to timeout for a stop; returns stop_requested().
  bool wait_for(std::chrono::milliseconds timeout);
  void request_stop() { stop_.store(true); }
  // The signal that stopped the process, 0 if none.
  int signal_number() const { return signal_.load(); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
};

}  // namespace mwd::runtime
