#include "latency_options.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <spdlog/fmt/fmt.h>

#include "mwd/runtime/yaml_config.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/service/bus_options.hpp"

namespace mwd::bench {

using core::Status;
using core::StatusCode;

Status read_config_file(const std::string& path, Options& o) {
  auto root = mwd::runtime::load_yaml_file(path);
  if (!root.ok()) return root.status();
  if (!root->IsMap()) return {StatusCode::kInvalidArgument, path + ": must be a map"};
  if (auto s = mwd::runtime::reject_unknown_keys(
          *root,
          {"log_level", "bus", "tools", "seconds", "rate_hz", "phase", "bin_dir", "baud",
           "drain_ms", "warmup_timeout_s", "acquisition_seconds", "service_log_level", "json",
           "csv_dir", "work_dir", "keep_work_dir", "compare_plain", "launchers"},
          path);
      !s.ok()) {
    return s;
  }
  for (auto s :
       {mwd::runtime::read_optional(*root, "log_level", o.log_level, path),
        mwd::runtime::read_optional(*root, "tools", o.tools, path),
        mwd::runtime::read_optional(*root, "seconds", o.seconds, path),
        mwd::runtime::read_optional(*root, "rate_hz", o.rate_hz, path),
        mwd::runtime::read_optional(*root, "phase", o.phase, path),
        mwd::runtime::read_optional(*root, "bin_dir", o.bin_dir, path),
        mwd::runtime::read_optional(*root, "baud", o.baud, path),
        mwd::runtime::read_optional(*root, "drain_ms", o.drain_ms, path),
        mwd::runtime::read_optional(*root, "warmup_timeout_s", o.warmup_timeout_s, path),
        mwd::runtime::read_optional(*root, "acquisition_seconds", o.acquisition_seconds, path),
        mwd::runtime::read_optional(*root, "service_log_level", o.service_log_level, path),
        mwd::runtime::read_optional(*root, "json", o.json_path, path),
        mwd::runtime::read_optional(*root, "work_dir", o.work_dir, path),
        mwd::runtime::read_optional(*root, "keep_work_dir", o.keep_work_dir, path),
        mwd::runtime::read_optional(*root, "compare_plain", o.compare_plain, path),
        mwd::runtime::read_optional(*root, "launchers", o.launchers, path)}) {
    if (!s.ok()) return s;
  }
  if ((*root)["bus"]) {
    if (auto s = mwd::service::read_bus_config((*root)["bus"], o.bus, path + ": bus"); !s.ok()) {
      return s;
    }
    o.domain_given = o.domain_given || static_cast<bool>((*root)["bus"]["domain_id"]);
  }
  return {};
}

Status add_launcher(const std::string& spec, Options& o) {
  const auto equals = spec.find('=');
  if (equals == std::string::npos) {
    return {StatusCode::kInvalidArgument,
            "launcher: SERVICE=COMMAND (e.g. mwd-solver=\"netns.sh exec NS\"), not '" + spec + "'"};
  }
  o.launchers[spec.substr(0, equals)] = spec.substr(equals + 1);
  return {};
}

std::vector<std::string> launcher_words(const std::string& command) {
  std::istringstream text(command);
  std::vector<std::string> words;
  for (std::string word; text >> word;) words.push_back(word);
  return words;
}

Status validate(Options& o, int runs) {
  if (o.tools.empty()) return {StatusCode::kInvalidArgument, "tools: give at least one count"};
  for (const int n : o.tools) {
    if (n < 1 || n > 1000) {
      return {StatusCode::kInvalidArgument, "tools: " + std::to_string(n) + " is not in 1..1000"};
    }
  }
  if (!(o.seconds > 0.0 && o.seconds <= 3600.0)) {
    return {StatusCode::kInvalidArgument, "seconds: must be in (0, 3600]"};
  }
  if (!(o.rate_hz > 0.0 && o.rate_hz <= 1000.0)) {
    return {StatusCode::kInvalidArgument, "rate_hz: must be in (0, 1000]"};
  }
  if (o.phase != "burst" && o.phase != "spread") {
    return {StatusCode::kInvalidArgument, "phase: burst | spread, not '" + o.phase + "'"};
  }
  if (auto s = mwd::serial::check_baud(o.baud); !s.ok()) return s;
  if (o.drain_ms < 0) return {StatusCode::kInvalidArgument, "drain_ms: must be >= 0"};
  if (!(o.warmup_timeout_s > 0.0)) {
    return {StatusCode::kInvalidArgument, "warmup_timeout_s: must be > 0"};
  }
  if (!(o.acquisition_seconds >= 0.0)) {
    return {StatusCode::kInvalidArgument, "acquisition_seconds: must be >= 0"};
  }
  for (const auto& [service, command] : o.launchers) {
    const auto& known = service_names();
    if (std::find(known.begin(), known.end(), service) == known.end()) {
      return {StatusCode::kInvalidArgument,
              "launcher: no service '" + service +
                  "' (mwd-solver, mwd-gateway, mwd-bare-relay or mwd-acquisition)"};
    }
    if (launcher_words(command).empty()) {
      return {StatusCode::kInvalidArgument, "launcher: an empty command for " + service};
    }
  }
  const mwd::transport::FastDdsBusConfig defaults;
  if (o.bus.participant_profile != defaults.participant_profile || !o.bus.writer_profiles.empty() ||
      !o.bus.reader_profiles.empty()) {
    return {StatusCode::kInvalidArgument,
            "bus: only domain_id, qos_file and security apply (the services run with their default "
            "profile names)"};
  }
  if (!o.bus.qos_file.empty()) {
    if (!std::ifstream(o.bus.qos_file).good()) {
      return {StatusCode::kIoError, "cannot read Fast DDS profiles file '" + o.bus.qos_file + "'"};
    }
    o.bus.qos_file = std::filesystem::absolute(o.bus.qos_file).string();
  }
  if (o.compare_plain && o.bus.security_dir.empty()) {
    return {StatusCode::kInvalidArgument,
            "compare_plain: needs a security directory (--security-dir) to compare with"};
  }
  if (!o.bus.security_dir.empty()) {
    o.bus.security_dir = std::filesystem::absolute(o.bus.security_dir).string();
  }
  if (!o.domain_given) {
    // A private range per invocation, so concurrent runs and tests on this host stay apart.
    o.bus.domain_id = 100 + static_cast<int>(::getpid() % 100);
  }
  if (o.bus.domain_id < 0 || o.bus.domain_id + runs - 1 > mwd::transport::kMaxDomainId) {
    return {StatusCode::kInvalidArgument,
            fmt::format("domain id: {} runs need ids {}..{}, beyond {}", runs, o.bus.domain_id,
                        o.bus.domain_id + runs - 1, mwd::transport::kMaxDomainId)};
  }
  return {};
}

}  // namespace mwd::bench
