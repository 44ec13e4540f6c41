#pragma once
// The gateway: attitudes from the bus to the legacy serial line and to the log store.
//
// Every attitude of every tool, valid or not, goes to the log writer with its QC. Attitudes of
// the line's one tool (config.tool_id) that decide_frame() accepts are encoded at once and put
// in a one-slot mailbox; a writer thread sends the newest one per frame interval (the line's
// frame time at its baud, or a slower min_interval). So the bus callback never waits for the
// line, a slow line never builds a backlog, and a frame replaced before it went out is counted
// as superseded. When nothing new arrived since the last frame, nothing is sent: the legacy
// host reads a gap as "no data", which is true, whereas a repeated frame would claim a fresh
// reading. For the same reason an attitude older than max_age on arrival (the history a
// restarted gateway receives from the solver) is logged but not framed.
//
// The line failing (EIO, hang-up: a pulled USB adapter) is logged, counted as a write error,
// and the port reopened with exponential backoff; attitudes keep flowing to the log meanwhile,
// and the first frame after reopening is the newest attitude not yet sent. A write that times
// out (the line does not drain) is a write error too, without a reopen.
//
// Failures: start() fails when the serial port cannot be opened (the message says why: missing
// device, not a tty, unsupported baud), when the header is not a valid legacy header, when no
// tool id is set, or when the bus refuses the subscription or the health writer.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/gateway/frame_policy.hpp"
#include "mwd/gateway/history_catch_up.hpp"
#include "mwd/gateway/latest_value.hpp"
#include "mwd/gateway/wits_output.hpp"
#include "mwd/log_store/log_writer.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/serial/serial_port.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::gateway {

struct GatewayConfig {
  serial::SerialPortConfig line;
  std::uint8_t header = core::kDefaultLegacyHeader;
  // The one tool the line carries; the default is the acquisition's default tool. Empty fails.
  std::string tool_id = "tool-1";
  std::chrono::milliseconds min_interval{0};  // 0: pace to the line's frame time
  bool reject_suspect = false;                // see frame_policy.hpp
  // Attitudes older than this on arrival (source to reception time) are logged, not framed:
  // the history a late-joining reader receives (see too_old_to_frame). 0: no limit.
  std::chrono::milliseconds max_age{2000};
  std::chrono::milliseconds write_timeout{250};
  std::chrono::milliseconds reopen_backoff_initial{100};
  std::chrono::milliseconds reopen_backoff_max{5000};
  std::string service_name = "mwd-gateway";
  // Read the solver's kept history into the log store at start, on a jump in a tool's
  // sequence and when a tool's attitudes come from another writer, for `catch_up_hold` after
  // the history reader matched (history_catch_up.hpp).
  bool catch_up = true;
  std::chrono::milliseconds catch_up_hold{3000};
};

struct GatewayStats {
  std::uint64_t attitudes_received = 0;  // every tool
  std::uint64_t frames_written = 0;
  std::uint64_t frames_superseded = 0;  // accepted, but a newer one replaced it before sending
  std::uint64_t frames_suspect = 0;     // accepted with a suspect-magnetic QC flag
  std::uint64_t write_errors = 0;       // failed or timed-out writes (the frame is lost)
  std::uint64_t port_reopens = 0;       // successful reopens after a failure
  std::uint64_t rejected = 0;           // attitudes of the line's tool that may not be framed
  std::uint64_t stale = 0;              // valid attitudes of the line's tool older than max_age
  std::uint64_t other_tools = 0;        // attitudes of tools the line does not carry
  std::uint64_t qc_flagged = 0;         // attitudes with a QC flag other than geometry
  std::uint64_t survey_stations = 0;    // survey stations received (all logged)
  std::uint64_t invalid_tool_ids = 0;   // attitudes and stations refused for their tool id
  std::uint64_t owner_changes = 0;      // a tool's attitudes from another writer (solver)
  std::uint64_t live_gaps = 0;          // a tool's live sequence jumped
  std::uint64_t catch_ups = 0;          // the kept history read (history_catch_up.hpp)
  std::uint64_t history_attitudes = 0;  // attitudes those catch-ups gave the log store
};

class GatewayService {
 public:
  // bus and log_writer must outlive the service. logger must not be null.
  GatewayService(transport::MessageBus& bus, log_store::LogWriter& log_writer, GatewayConfig config,
                 std::shared_ptr<spdlog::logger> logger);
  ~GatewayService();  // stop()
  GatewayService(const GatewayService&) = delete;
  GatewayService& operator=(const GatewayService&) = delete;

  // Optional, before start(): the WITS output also gets the line tool's attitudes and survey
  // stations. Not owned.
  void set_wits_output(WitsOutput* wits) { wits_ = wits; }

  // Opens the port, starts the writer thread, then subscribes. Call once.
  core::Status start();
  // Unsubscribes, stops the writer (an unsent frame is dropped, counted as superseded) and
  // closes the port. Idempotent.
  void stop();

  GatewayStats stats() const;
  // The counters as a health message (service name, time, counters, detail text).
  transport::ServiceHealthMsg health_message() const;
  // Publishes health_message() on the health topic; fails when the bus write fails.
  core::Status publish_health();
  // A one-line summary of the counters, for the log.
  std::string stats_text() const;
  // The log store's open sequence gaps: "gaps=<ranges> missing=<sequences> gap_ranges=<list>",
  // the list as "tool-1:600-899,1200;tool-2:5-9" (at most kGapRangesReported ranges, then
  // ";...(+N)"), or "none".
  std::string gaps_text() const;
  static constexpr std::size_t kGapRangesReported = 20;
  // The interval frames are paced to.
  std::chrono::nanoseconds frame_interval() const { return interval_; }

 private:
  void on_attitude(const transport::AttitudeMsg& attitude, const transport::ReceiveInfo& info);
  void run_writer();
  // Tries to open the port until it opens or stop; waits with backoff between attempts.
  bool reopen_port(std::unique_lock<std::mutex>& lock);
  void write_frame(const core::LegacyFrameBytes& frame);

  transport::MessageBus& bus_;
  log_store::LogWriter& log_writer_;
  const GatewayConfig config_;
  const FramePolicy policy_;
  const std::chrono::nanoseconds interval_;
  std::shared_ptr<spdlog::logger> logger_;

  std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>> health_writer_;
  std::unique_ptr<transport::Subscription> subscription_;
  std::unique_ptr<transport::Subscription> station_subscription_;
  std::unique_ptr<HistoryCatchUp> catch_up_;
  std::atomic<std::uint64_t> history_attitudes_{0};
  std::atomic<std::uint64_t> owner_changes_at_stop_{0};
  std::atomic<std::uint64_t> live_gaps_at_stop_{0};
  std::atomic<std::uint64_t> catch_ups_at_stop_{0};
  WitsOutput* wits_ = nullptr;

  // Guards the mailbox and stop_; the writer waits on wake_.
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  LatestValue<core::LegacyFrameBytes> mailbox_;
  bool stop_ = false;
  bool started_ = false;

  // The writer thread's own (no lock): the port and the error state.
  std::optional<serial::SerialPort> port_;
  bool in_error_run_ = false;

  // Touched by the bus callback only (one message at a time per subscription).
  std::set<std::string> other_tools_seen_;
  bool in_reject_run_ = false;
  bool in_stale_run_ = false;

  std::atomic<std::uint64_t> attitudes_received_{0};
  std::atomic<std::uint64_t> frames_written_{0};
  std::atomic<std::uint64_t> frames_superseded_{0};
  std::atomic<std::uint64_t> frames_suspect_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> port_reopens_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> stale_{0};
  std::atomic<std::uint64_t> other_tools_{0};
  std::atomic<std::uint64_t> qc_flagged_{0};
  std::atomic<std::uint64_t> invalid_tool_ids_{0};
  // Counts and (the first few times) logs a tool id check_tool_id refuses; true when refused.
  bool refuse_tool_id(const std::string& tool_id, const char* what);
  std::atomic<std::uint64_t> stations_received_{0};

  std::thread writer_;
};

}  // namespace mwd::gateway
