#include "mwd/recorder/recorder_config.hpp"

#include <ctime>

#include "mwd/mcap/mcap_types.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/transport/fastdds_topics.hpp"

namespace mwd::recorder {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, message};
}

core::Status check_top_level(const YAML::Node& root, const char* section,
                             const std::string& where) {
  if (!root.IsMap()) return invalid(where + ": must be a map (log_level, bus, " + section + ")");
  return runtime::reject_unknown_keys(root, {"log_level", "bus", section}, where);
}

core::Status check_topics(const std::vector<std::string>& topics, const std::string& what) {
  for (const std::string& topic : topics) {
    if (transport::find_fastdds_topic(topic) == nullptr) {
      std::string known;
      for (const auto& t : transport::fastdds_topics()) known += " " + t.topic;
      return invalid(what + ": '" + topic + "' is not one of the rig's topics (" + known.substr(1) +
                     ")");
    }
  }
  return {};
}

}  // namespace

core::Status read_record_config(const YAML::Node& root, RecordConfig& config,
                                const std::string& where) {
  if (auto s = check_top_level(root, "record", where); !s.ok()) return s;
  RecordConfig parsed = config;
  if (auto s = runtime::read_optional(root, "log_level", parsed.log_level, where); !s.ok()) {
    return s;
  }
  if (const YAML::Node section = root["record"]) {
    const std::string at = where + ".record";
    if (!section.IsMap()) return invalid(at + ": must be a map");
    if (auto s = runtime::reject_unknown_keys(
            section,
            {"output", "topics", "compression", "chunk_size", "split_size_mb", "split_duration_s",
             "duration_s", "flush_interval_s"},
            at);
        !s.ok()) {
      return s;
    }
    for (auto s :
         {runtime::read_optional(section, "output", parsed.output, at),
          runtime::read_optional(section, "topics", parsed.topics, at),
          runtime::read_optional(section, "compression", parsed.compression, at),
          runtime::read_optional(section, "chunk_size", parsed.chunk_size, at),
          runtime::read_optional(section, "split_size_mb", parsed.split_size_mb, at),
          runtime::read_optional(section, "split_duration_s", parsed.split_duration_s, at),
          runtime::read_optional(section, "duration_s", parsed.duration_s, at),
          runtime::read_optional(section, "flush_interval_s", parsed.flush_interval_s, at)}) {
      if (!s.ok()) return s;
    }
  }
  if (auto s = validate_record_config(parsed); !s.ok()) return invalid(where + ": " + s.message());
  config = std::move(parsed);
  return {};
}

core::Status validate_record_config(const RecordConfig& config) {
  if (auto parsed = mcap::parse_compression(config.compression); !parsed.ok()) {
    return invalid("compression: " + parsed.status().message());
  }
  if (config.chunk_size == 0) return invalid("chunk_size: must be positive");
  if (config.split_size_mb < 0.0) return invalid("split_size_mb: must not be negative");
  if (config.split_duration_s < 0.0) return invalid("split_duration_s: must not be negative");
  if (config.duration_s < 0.0) return invalid("duration_s: must not be negative");
  if (!(config.flush_interval_s > 0.0 && config.flush_interval_s <= 60.0)) {
    return invalid("flush_interval_s: must be in (0, 60]");
  }
  return check_topics(config.topics, "topics");
}

core::Status read_replay_config(const YAML::Node& root, ReplayConfig& config,
                                const std::string& where) {
  if (auto s = check_top_level(root, "replay", where); !s.ok()) return s;
  ReplayConfig parsed = config;
  if (auto s = runtime::read_optional(root, "log_level", parsed.log_level, where); !s.ok()) {
    return s;
  }
  if (const YAML::Node section = root["replay"]) {
    const std::string at = where + ".replay";
    if (!section.IsMap()) return invalid(at + ": must be a map");
    if (auto s =
            runtime::reject_unknown_keys(section,
                                         {"topics", "rate", "start_offset_s", "duration_s", "loop",
                                          "wait_for_readers_s", "ack_timeout_s", "progress"},
                                         at);
        !s.ok()) {
      return s;
    }
    for (auto s :
         {runtime::read_optional(section, "topics", parsed.topics, at),
          runtime::read_optional(section, "rate", parsed.rate, at),
          runtime::read_optional(section, "start_offset_s", parsed.start_offset_s, at),
          runtime::read_optional(section, "duration_s", parsed.duration_s, at),
          runtime::read_optional(section, "loop", parsed.loop, at),
          runtime::read_optional(section, "wait_for_readers_s", parsed.wait_for_readers_s, at),
          runtime::read_optional(section, "ack_timeout_s", parsed.ack_timeout_s, at),
          runtime::read_optional(section, "progress", parsed.progress, at)}) {
      if (!s.ok()) return s;
    }
  }
  if (auto s = validate_replay_config(parsed); !s.ok()) return invalid(where + ": " + s.message());
  config = std::move(parsed);
  return {};
}

core::Status validate_replay_config(const ReplayConfig& config) {
  if (!(config.rate >= 0.0)) return invalid("rate: must be 0 (as fast as possible) or positive");
  if (!(config.start_offset_s >= 0.0)) return invalid("start_offset_s: must not be negative");
  if (!(config.duration_s >= 0.0)) return invalid("duration_s: must not be negative");
  if (!(config.wait_for_readers_s >= 0.0)) {
    return invalid("wait_for_readers_s: must not be negative");
  }
  if (!(config.ack_timeout_s >= 0.0)) return invalid("ack_timeout_s: must not be negative");
  return {};
}

std::string default_output_name(std::int64_t wall_ns) {
  const std::time_t seconds = static_cast<std::time_t>(wall_ns / 1000000000);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof text, "rig-%Y%m%dT%H%M%SZ.mcap", &utc);
  return text;
}

}  // namespace mwd::recorder
