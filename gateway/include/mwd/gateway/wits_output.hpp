#pragma once
// The gateway's WITS level 0 output (optional): for the line's tool, a survey record (WITS
// record 7) for every survey station and a live toolface record for the newest attitude at
// most every live_interval, plus a heartbeat record every heartbeat_interval, on a second
// serial device or a TCP port (wits_sink.hpp). Item numbers come from the item map.
//
// Depth and position items: a station with a measured depth gets 0708; with the tool's station
// history (set_station_history: the log store's stations of the tool that have a depth and are
// not excluded) the gateway computes the trajectory by minimum curvature from the tie-on
// (default: the wellhead, md 0, vertical) and sends TVD, north, east and dogleg severity (per
// 30 m) of the station too. Azimuths are the corrected ones (grid, else true, else magnetic).
//
// A thread of its own sends, so the bus callbacks never wait for the WITS link. Survey records
// are queued and sent in order (never replaced); a live toolface record waiting to go is
// replaced by a newer one. A record the sink refuses is counted and logged (rate-limited).
//
// What can fail: nothing at run time; check_wits_config() refuses (kInvalidArgument) a heartbeat
// interval above 30 s or not positive, decimals outside 0..9, and a negative live interval.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/core/survey/trajectory.hpp"
#include "mwd/gateway/wits_sink.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/transport/messages.hpp"
#include "mwd/wits/wits_records.hpp"

namespace mwd::gateway {

struct WitsConfig {
  bool enabled = false;
  serial::SerialPortConfig line;  // line.device set: WITS on a serial device
  std::string tcp_bind = "0.0.0.0";
  int tcp_port = -1;  // >= 0: WITS on a TCP port (0: any free port)
  wits::ItemMap items;
  int decimals = 2;
  std::chrono::milliseconds live_interval{1000};
  std::chrono::milliseconds heartbeat_interval{30000};
  std::string well_id = "MWD";
  core::survey::TieOn tie_on;  // where the trajectory starts: the wellhead unless set
};

core::Status check_wits_config(const WitsConfig& config);

struct WitsStats {
  std::uint64_t survey_records = 0;
  std::uint64_t live_records = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t live_superseded = 0;  // replaced by a newer one before it went out
  std::uint64_t nothing_to_send = 0;  // an attitude or station with no mapped, known value
};

class WitsOutput {
 public:
  // tool_id: the one tool the WITS output carries (the serial line's). logger must not be null.
  WitsOutput(WitsConfig config, std::string tool_id, std::unique_ptr<WitsSink> sink,
             std::shared_ptr<spdlog::logger> logger);
  ~WitsOutput();  // stop()
  WitsOutput(const WitsOutput&) = delete;
  WitsOutput& operator=(const WitsOutput&) = delete;

  void start();
  void stop();  // sends what is queued first (bounded by the sink's timeouts)

  // Before start(): where the tool's earlier stations come from (called on the output's thread).
  using StationHistory =
      std::function<core::Result<std::vector<transport::SurveyStationMsg>>(const std::string&)>;
  void set_station_history(StationHistory history) { history_ = std::move(history); }

  void on_attitude(const transport::AttitudeMsg& attitude);
  void on_survey_station(const transport::SurveyStationMsg& station);

  WitsStats stats() const;
  const WitsSink& sink() const { return *sink_; }

 private:
  void run();
  void send(const std::string& record, std::uint64_t WitsStats::*counter);
  void send_survey(const transport::SurveyStationMsg& station);

  const WitsConfig config_;
  const std::string tool_id_;
  std::unique_ptr<WitsSink> sink_;
  std::shared_ptr<spdlog::logger> logger_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  StationHistory history_;
  std::deque<transport::SurveyStationMsg> surveys_;
  std::optional<std::string> live_;
  std::chrono::steady_clock::time_point next_live_allowed_{};
  WitsStats stats_;
  bool stop_ = false;
  bool in_failure_run_ = false;
  std::thread thread_;
};

// The survey values a station gives by itself: attitude and measured depth (position items
// need the trajectory: survey_values_with_position).
wits::SurveyValues survey_values_of(const transport::SurveyStationMsg& station);
// The corrected azimuth of a station: grid, else true, else magnetic.
double corrected_azimuth_deg(const transport::AttitudeMsg& attitude);
// The station's values with TVD, north, east and DLS from the trajectory of `history` (the
// tool's stations with a depth, in any order; the station itself is added when missing).
// Fails when the trajectory cannot be computed (e.g. a U-turn); the caller sends the station's
// own values then.
core::Result<wits::SurveyValues> survey_values_with_position(
    const transport::SurveyStationMsg& station,
    const std::vector<transport::SurveyStationMsg>& history, const core::survey::TieOn& tie_on);

}  // namespace mwd::gateway
