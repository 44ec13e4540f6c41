#pragma once
// The services of one latency run, as child processes: each started from the tool's bin
// directory with the run's log level and profiles file, its output in a numbered log in the work
// directory. Destroying it stops whatever still runs.
//
// Failures: start() fails as ChildProcess::start does; check_alive() names the first child
// that exited, with the end of its log; stop_all() names a child that had to be killed or
// exited with a non-zero status.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "latency_run.hpp"
#include "mwd/core/status.hpp"

namespace mwd::bench {

class Services {
 public:
  core::Status start(const Context& ctx, const std::string& name, std::vector<std::string> args);

  // The first child that is no longer running, with its status and log, as an error.
  core::Status check_alive();

  // A message naming each child and the end of its log, for a service that did not answer.
  std::string logs() const;

  std::map<std::string, ProcessMemory> memory() const;

  // Each child's pid, by name.
  std::map<std::string, pid_t> pids() const;

  // CPU seconds each child has used so far.
  std::map<std::string, double> cpu_seconds() const;

  // SIGTERM to every child, then waits for each. Each child's last summary line goes into
  // shutdown_lines (when given).
  core::Status stop_all(std::map<std::string, std::string>* shutdown_lines);

 private:
  std::vector<std::unique_ptr<ChildProcess>> children_;
  int started_ = 0;
};

}  // namespace mwd::bench
