#include "latency_services.hpp"

#include <signal.h>

#include <sstream>

namespace mwd::bench {

using core::Status;
using core::StatusCode;

namespace {

// The last line of a log that contains `marker`, without the spdlog prefix.
std::string last_line_with(const std::string& log, const std::string& marker) {
  std::istringstream lines(log);
  std::string line, found;
  while (std::getline(lines, line)) {
    if (line.find(marker) != std::string::npos) found = line;
  }
  const auto start = found.find(marker);
  return start == std::string::npos ? found : found.substr(start);
}

}  // namespace

Status Services::start(const Context& ctx, const std::string& name, std::vector<std::string> args) {
  std::vector<std::string> argv;
  if (const auto launcher = ctx.options.launchers.find(name);
      launcher != ctx.options.launchers.end()) {
    argv = launcher_words(launcher->second);
  }
  argv.push_back(ctx.bin_dir + "/" + name);
  argv.insert(argv.end(), args.begin(), args.end());
  argv.insert(argv.end(), {"--log-level", ctx.options.service_log_level});
  if (!ctx.options.bus.security_dir.empty()) {  // each service as its own identity
    argv.insert(argv.end(), {"--security-dir", ctx.options.bus.security_dir});
  }
  if (!ctx.options.bus.qos_file.empty()) {
    argv.insert(argv.end(), {"--qos-file", ctx.options.bus.qos_file});
  }
  const std::string log = ctx.work_dir + "/" + name + "-" + std::to_string(++started_) + ".log";
  auto child = ChildProcess::start(name, argv, log);
  if (!child.ok()) return child.status();
  children_.push_back(std::move(child).value());
  return {};
}

Status Services::check_alive() {
  for (auto& child : children_) {
    if (const auto status = child->exit_status()) {
      return {StatusCode::kIoError, child->name() + " exited with status " +
                                        std::to_string(*status) + "; its log (" +
                                        child->log_path() + "):\n" + child->log_tail()};
    }
  }
  return {};
}

std::string Services::logs() const {
  std::string text;
  for (const auto& child : children_) {
    text += "--- " + child->name() + " (" + child->log_path() + "):\n" + child->log_tail(1500);
  }
  return text;
}

std::map<std::string, ProcessMemory> Services::memory() const {
  std::map<std::string, ProcessMemory> memory;
  for (const auto& child : children_) {
    auto read = mwd::bench::read_process_memory(child->pid());
    if (read.ok()) memory[child->name()] = *read;
  }
  return memory;
}

std::map<std::string, pid_t> Services::pids() const {
  std::map<std::string, pid_t> pids;
  for (const auto& child : children_) pids[child->name()] = child->pid();
  return pids;
}

std::map<std::string, double> Services::cpu_seconds() const {
  std::map<std::string, double> cpu;
  for (const auto& child : children_) {
    auto read = mwd::bench::read_process_cpu_seconds(child->pid());
    if (read.ok()) cpu[child->name()] = *read;
  }
  return cpu;
}

Status Services::stop_all(std::map<std::string, std::string>* shutdown_lines) {
  for (auto& child : children_) {
    if (child->running()) ::kill(child->pid(), SIGTERM);
  }
  std::string problems;
  for (auto& child : children_) {
    const int status = child->stop();
    if (child->killed()) {
      problems += child->name() + " did not stop on SIGTERM and was killed; ";
    } else if (status != 0) {
      problems += child->name() + " exited with status " + std::to_string(status) + " (log " +
                  child->log_path() + "); ";
    }
    if (shutdown_lines != nullptr) {
      const std::string log = child->log_tail(20000);
      for (const char* marker : {"at shutdown:", "stopped:", "relayed"}) {
        const std::string line = last_line_with(log, marker);
        if (!line.empty()) (*shutdown_lines)[child->name()] = line;
      }
    }
  }
  children_.clear();
  if (!problems.empty()) return {StatusCode::kIoError, problems};
  return {};
}

}  // namespace mwd::bench
