#pragma once
// Fast DDS's own log (eprosima::fastdds::dds::Log: discovery, transport, XML warnings) into a
// service's logger, so that every line a service writes has the one log format. Its messages
// are escaped (runtime::escape_for_log): they may quote names a peer chose.

#include <memory>

#include <spdlog/logger.h>

namespace mwd::service {

// Replaces Fast DDS's consumers (its own stdout format) with one that writes to logger:
// Fast DDS errors as errors, warnings as warnings, infos at debug. A run of one repeated entry
// is its first line and then one with the count (LogRepeats, a window of 10 s). Fast DDS's
// verbosity follows the logger's level. Call again to switch the logger.
void route_fastdds_log(const std::shared_ptr<spdlog::logger>& logger);

// Waits until Fast DDS's logging thread has handed every queued entry to the consumers (its log
// is asynchronous), and reports the count of a run of repeats still open: called before a
// process ends, so the last messages are not lost.
void flush_fastdds_log();

}  // namespace mwd::service
