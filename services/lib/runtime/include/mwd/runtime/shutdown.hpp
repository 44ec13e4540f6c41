#pragma once
// Clean shutdown on SIGINT and SIGTERM: the signals are blocked in every thread and taken
// synchronously (sigtimedwait) by the thread that calls wait_for() or stop_requested(), so no
// handler runs in the middle of a DDS callback. Nothing happens in the background: a loop must
// call one of the two to notice a signal.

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

  // True once SIGINT or SIGTERM arrived (or request_stop was called); takes a pending signal
  // without waiting.
  bool stop_requested();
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
