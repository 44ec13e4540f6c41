#pragma once
// The services the latency tool runs, as child processes: started with their output in a log
// file, asked to stop with SIGTERM, killed with SIGKILL when they do not stop in time, and
// their resident memory read from /proc/<pid>/status and their CPU time from /proc/<pid>/stat.
//
// A child gets SIGTERM when the tool dies (PR_SET_PDEATHSIG), so a killed tool leaves no
// service running. Children start with every signal unblocked (the tool's ShutdownSignal
// blocks SIGINT and SIGTERM, and a blocked mask survives exec).
//
// Failures: start() fails (kIoError) when the executable does not exist or is not executable,
// when fork fails, or when exec fails (the message carries errno's text); a child that starts
// and then exits shows in exit_status(). read_process_memory fails (kIoError) when the
// process's status file cannot be read (it exited).

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::bench {

class ChildProcess {
 public:
  // argv[0] is the executable's path; stdout and stderr go to log_path (truncated).
  static core::Result<std::unique_ptr<ChildProcess>> start(std::string name,
                                                           const std::vector<std::string>& argv,
                                                           const std::string& log_path);
  ~ChildProcess();  // stop(), if still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  pid_t pid() const { return pid_; }
  const std::string& log_path() const { return log_path_; }

  // The exit status once it exited (128 + signal when a signal ended it); nothing while it runs.
  std::optional<int> exit_status();
  bool running() { return !exit_status().has_value(); }

  // SIGTERM, then up to `grace` for it to exit, then SIGKILL. Returns the exit status;
  // killed() tells whether SIGKILL was needed.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(10000));
  bool killed() const { return killed_; }

  // The last max_bytes of its log, for error messages.
  std::string log_tail(std::size_t max_bytes = 2000) const;

 private:
  ChildProcess(std::string name, pid_t pid, std::string log_path)
      : name_(std::move(name)), pid_(pid), log_path_(std::move(log_path)) {}

  std::string name_;
  pid_t pid_;
  std::string log_path_;
  std::optional<int> status_;
  bool killed_ = false;
};

struct ProcessMemory {
  std::int64_t rss_kib = 0;  // VmRSS: resident now
  std::int64_t hwm_kib = 0;  // VmHWM: the peak resident size
};

core::Result<ProcessMemory> read_process_memory(pid_t pid);

// CPU time the process has used so far (user + system, from /proc/<pid>/stat), in seconds.
core::Result<double> read_process_cpu_seconds(pid_t pid);

}  // namespace mwd::bench
