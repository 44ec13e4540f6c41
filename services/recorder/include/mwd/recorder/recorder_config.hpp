#pragma once
// The settings of mwd-record and mwd-replay as plain structs with defaults, and the YAML
// sections that set them (`record:` and `replay:`, beside the shared `log_level` and `bus:`).
//
// What can fail: the readers return kInvalidArgument naming the file and key for an unknown
// key, a value of the wrong type or out of range (a negative duration, an unknown
// compression, a topic that is not the rig's); validate_* check the merged values the same
// way after the flags are applied.

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"

namespace mwd::recorder {

struct RecordConfig {
  std::string log_level = "info";
  std::string output;                // empty: rig-<UTC timestamp>.mcap
  std::vector<std::string> topics;   // empty: every rig topic
  std::string compression = "zstd";  // zstd | lz4 | none
  std::uint64_t chunk_size = 1 << 20;
  double split_size_mb = 0.0;     // 0: no split by size
  double split_duration_s = 0.0;  // 0: no split by duration
  double duration_s = 0.0;        // 0: until stopped
  double flush_interval_s = 1.0;  // a chunk reaches the disk at least this often
};

struct ReplayConfig {
  std::string log_level = "info";
  std::vector<std::string> topics;  // empty: every channel of the file
  double rate = 1.0;                // 0: as fast as possible
  double start_offset_s = 0.0;
  double duration_s = 0.0;  // 0: to the end
  bool loop = false;
  double wait_for_readers_s = 5.0;
  double ack_timeout_s = 10.0;
  bool progress = false;
};

// Reads `log_level` and the `record:` section of a parsed file (other top-level keys than
// log_level, bus and record are rejected).
core::Status read_record_config(const YAML::Node& root, RecordConfig& config,
                                const std::string& where);
core::Status validate_record_config(const RecordConfig& config);

core::Status read_replay_config(const YAML::Node& root, ReplayConfig& config,
                                const std::string& where);
core::Status validate_replay_config(const ReplayConfig& config);

// "rig-20260102T030405Z.mcap" for a wall-clock time in ns.
std::string default_output_name(std::int64_t wall_ns);

}  // namespace mwd::recorder
