#include "mwd/gateway/wits_output.hpp"

#include <algorithm>
#include <cmath>

namespace mwd::gateway {

core::Status check_wits_config(const WitsConfig& config) {
  const auto invalid = [](const std::string& m) {
    return core::Status{core::StatusCode::kInvalidArgument, "wits: " + m};
  };
  if (config.heartbeat_interval.count() <= 0 || config.heartbeat_interval.count() > 30000) {
    return invalid("heartbeat_interval_ms must be 1..30000 (a heartbeat at least every 30 s)");
  }
  if (config.decimals < 0 || config.decimals > 9) return invalid("decimals must be 0..9");
  if (config.live_interval.count() < 0) return invalid("live_interval_ms must not be negative");
  if (config.enabled && config.line.device.empty() && config.tcp_port < 0) {
    return invalid("enabled, but neither a device nor a tcp_port is set");
  }
  if (config.tcp_port > 65535) return invalid("tcp_port must be 0..65535");
  if (!config.items.heartbeat)
    return invalid("items.heartbeat must be mapped (the link's heartbeat)");
  return {};
}

double corrected_azimuth_deg(const transport::AttitudeMsg& a) {
  // Grid where a convergence is set, else true, else magnetic.
  return std::isfinite(a.azimuth_grid_deg)   ? a.azimuth_grid_deg
         : std::isfinite(a.azimuth_true_deg) ? a.azimuth_true_deg
                                             : a.azimuth_magnetic_deg;
}

wits::SurveyValues survey_values_of(const transport::SurveyStationMsg& station) {
  const transport::AttitudeMsg& a = station.attitude;
  wits::SurveyValues v;
  v.measured_depth = station.measured_depth_m;
  v.inclination_deg = a.inclination_deg;
  v.azimuth_deg = corrected_azimuth_deg(a);
  v.magnetic_toolface_deg = a.magnetic_toolface_deg;
  v.gravity_toolface_deg = a.gravity_toolface_deg;
  return v;
}

core::Result<wits::SurveyValues> survey_values_with_position(
    const transport::SurveyStationMsg& station,
    const std::vector<transport::SurveyStationMsg>& history, const core::survey::TieOn& tie_on) {
  const auto same = [&station](const transport::SurveyStationMsg& s) {
    return s.tool_id == station.tool_id && s.t_first_ns == station.t_first_ns &&
           s.t_last_ns == station.t_last_ns;
  };
  std::vector<transport::SurveyStationMsg> stations;
  bool included = false;
  for (const auto& s : history) {
    if (!std::isfinite(s.measured_depth_m) || s.measured_depth_m <= tie_on.md) continue;
    included = included || same(s);
    stations.push_back(s);
  }
  if (!included) stations.push_back(station);
  std::sort(stations.begin(), stations.end(),
            [](const auto& a, const auto& b) { return a.measured_depth_m < b.measured_depth_m; });
  core::survey::TrajectoryOptions options;
  options.tie_on = tie_on;
  std::vector<core::survey::Station> points;
  std::size_t index = 0;
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const auto& a = stations[i].attitude;
    // Vertical: the azimuth is undefined and ignored; 0 keeps the station valid.
    const double azimuth = std::isfinite(corrected_azimuth_deg(a)) ? corrected_azimuth_deg(a) : 0.0;
    points.push_back({stations[i].measured_depth_m, a.inclination_deg, azimuth});
    if (same(stations[i])) index = i;
  }
  auto trajectory = core::survey::compute_trajectory(points, options);
  if (!trajectory.ok()) return trajectory.status();
  const core::survey::TrajectoryPoint& p = trajectory.value().at(index);
  wits::SurveyValues v = survey_values_of(station);
  v.vertical_depth = p.tvd;
  v.north = p.north;
  v.east = p.east;
  v.dogleg_severity = p.dls;
  return v;
}

WitsOutput::WitsOutput(WitsConfig config, std::string tool_id, std::unique_ptr<WitsSink> sink,
                       std::shared_ptr<spdlog::logger> logger)
    : config_(std::move(config)),
      tool_id_(std::move(tool_id)),
      sink_(std::move(sink)),
      logger_(std::move(logger)) {}

WitsOutput::~WitsOutput() {
  stop();
}

void WitsOutput::start() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void WitsOutput::stop() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void WitsOutput::on_attitude(const transport::AttitudeMsg& attitude) {
  if (attitude.tool_id != tool_id_) return;
  const auto now = std::chrono::steady_clock::now();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (now < next_live_allowed_) return;
    auto record = wits::live_toolface_record(attitude.toolface_deg, attitude.toolface_kind,
                                             config_.items, {config_.decimals});
    if (!record.ok()) {
      ++stats_.nothing_to_send;
      return;
    }
    if (live_) ++stats_.live_superseded;
    live_ = std::move(record).value();
    next_live_allowed_ = now + config_.live_interval;
  }
  wake_.notify_one();
}

void WitsOutput::on_survey_station(const transport::SurveyStationMsg& station) {
  if (station.tool_id != tool_id_) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    surveys_.push_back(station);
  }
  wake_.notify_one();
}

void WitsOutput::send_survey(const transport::SurveyStationMsg& station) {
  wits::SurveyValues values = survey_values_of(station);
  if (history_ && std::isfinite(station.measured_depth_m)) {
    auto history = history_(station.tool_id);
    auto positioned = history.ok()
                          ? survey_values_with_position(station, history.value(), config_.tie_on)
                          : core::Result<wits::SurveyValues>(history.status());
    if (positioned.ok()) {
      values = positioned.value();
    } else {
      logger_->warn("survey at {:.2f} m: no position for WITS ({}); sending its attitude",
                    station.measured_depth_m, positioned.status().message());
    }
  }
  auto record = wits::survey_record(values, config_.items, {config_.decimals});
  if (!record.ok()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.nothing_to_send;
    logger_->warn("survey station of tool {} gives no WITS item: {}", station.tool_id,
                  record.status().message());
    return;
  }
  send(record.value(), &WitsStats::survey_records);
}

void WitsOutput::send(const std::string& record, std::uint64_t WitsStats::*counter) {
  const core::Status sent = sink_->send(record);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (sent.ok()) {
    ++(stats_.*counter);
    if (in_failure_run_) logger_->info("WITS {} takes records again", sink_->describe());
    in_failure_run_ = false;
    return;
  }
  ++stats_.send_failures;
  if (!in_failure_run_) {
    logger_->warn("WITS record not sent on {}: {} (further failures at debug level)",
                  sink_->describe(), sent.message());
    in_failure_run_ = true;
  } else {
    logger_->debug("WITS record not sent: {}", sent.message());
  }
}

void WitsOutput::run() {
  auto next_heartbeat = std::chrono::steady_clock::now();  // one at once: the link is up
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait_until(lock, next_heartbeat,
                     [this] { return stop_ || !surveys_.empty() || live_.has_value(); });
    const bool stopping = stop_;
    std::deque<transport::SurveyStationMsg> surveys;
    surveys.swap(surveys_);
    std::optional<std::string> live;
    live.swap(live_);
    lock.unlock();
    for (const auto& station : surveys) send_survey(station);
    if (live) send(*live, &WitsStats::live_records);
    const auto now = std::chrono::steady_clock::now();
    if (!stopping && now >= next_heartbeat) {
      auto beat = wits::heartbeat_record(config_.items, config_.well_id);
      if (beat.ok()) send(beat.value(), &WitsStats::heartbeats);
      next_heartbeat = now + config_.heartbeat_interval;
    }
    lock.lock();
    if (stopping) break;
  }
}

WitsStats WitsOutput::stats() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace mwd::gateway
