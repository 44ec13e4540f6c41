#pragma once
// The settings of mwd-pipeline-latency: a YAML config file (the flags' long names with
// underscores, and bus), then the flags given over it, then checked as a whole.
//
// Failures: read_config_file fails (kInvalidArgument / kIoError) for an unreadable file, an
// unknown key or a value of the wrong type; validate fails (kInvalidArgument, kIoError for an
// unreadable profiles file) naming the setting out of range.

#include <map>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::bench {

inline constexpr const char* kTool = "mwd-pipeline-latency";

// The services this tool starts: the only names a launcher can be given for.
inline const std::vector<std::string>& service_names() {
  static const std::vector<std::string> names{"mwd-solver", "mwd-gateway", "mwd-bare-relay",
                                              "mwd-acquisition"};
  return names;
}

struct Options {
  std::vector<int> tools{1, 10, 100};
  double seconds = 10.0;
  double rate_hz = 100.0;
  std::string phase = "burst";  // burst: every tool at the tick; spread: tools staggered over it
  std::string bin_dir;          // empty: this executable's directory
  int baud = 921600;
  int drain_ms = 2000;
  double warmup_timeout_s = 30.0;
  double acquisition_seconds = 5.0;  // 0: no acquisition run
  std::string service_log_level = "info";
  std::string json_path;
  std::string csv_dir;   // one CSV of every sample per run, when set
  std::string work_dir;  // empty: a fresh directory under $TMPDIR, removed at the end
  bool keep_work_dir = false;
  bool compare_plain = false;  // with bus.security_dir: every run plain too, side by side
  std::string log_level = "info";
  // Service name -> the command words put before its own (e.g. "netns.sh exec NS", to run it
  // on another host). The command must end by exec'ing the service, so that the child's pid is
  // the service's (its CPU, memory and SIGTERM); words are split at blanks, with no quoting.
  std::map<std::string, std::string> launchers;
  mwd::transport::FastDdsBusConfig bus;
  bool domain_given = false;
};

// Adds "SERVICE=COMMAND" (the --launcher flag) to o.launchers; fails (kInvalidArgument) without
// the '=' (validate checks the name and the command).
core::Status add_launcher(const std::string& spec, Options& o);

// A launcher's words, split at blanks.
std::vector<std::string> launcher_words(const std::string& command);

core::Status read_config_file(const std::string& path, Options& o);

// Checks every setting; fills in the defaults that depend on the host (the domain id from the
// pid, an absolute profiles path). `runs` runs each take a domain id of their own.
core::Status validate(Options& o, int runs);

}  // namespace mwd::bench
