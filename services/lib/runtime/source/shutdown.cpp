#include "mwd/runtime/shutdown.hpp"

#include <signal.h>
#include <time.h>

namespace mwd::runtime {
namespace {

sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

ShutdownSignal::~ShutdownSignal() = default;

bool ShutdownSignal::wait_for(std::chrono::milliseconds timeout) {
  if (stop_.load()) return true;
  const sigset_t set = stop_signals();
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
  const int sig = sigtimedwait(&set, nullptr, &ts);
  if (sig > 0) {
    signal_.store(sig);
    stop_.store(true);
  }
  return stop_.load();
}

bool ShutdownSignal::stop_requested() {
  return wait_for(std::chrono::milliseconds(0));
}

}  // namespace mwd::runtime
