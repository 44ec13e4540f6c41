#include "mwd/solver/solver_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "mwd/core/qc_flags.hpp"
#include "mwd/core/survey_station.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/peer_text.hpp"

namespace mwd::solver {
namespace {

constexpr std::uint32_t kSuspectMask =
    core::kQcTotalFieldOutOfTolerance | core::kQcDipOutOfTolerance | core::kQcHemisphereAmbiguous;

bool usable_gain(double counts_per_gauss) {
  return std::isfinite(counts_per_gauss) && counts_per_gauss > 0.0;
}

}  // namespace

SolverService::SolverService(transport::MessageBus& bus, SolverServiceConfig config,
                             std::shared_ptr<spdlog::logger> logger)
    : bus_(bus),
      config_(std::move(config)),
      logger_(std::move(logger)),
      reference_(common::SiteReference::create(
          {config_.solver.reference, config_.declination_typed}, config_.reference_site)),
      calibrations_(config_.calibrations) {}

SolverService::~SolverService() {
  stop();
}

core::Status SolverService::start() {
  if (!reference_.ok()) return reference_.status();
  auto attitude = bus_.writer<transport::AttitudeMsg>();
  if (!attitude.ok()) return attitude.status();
  attitude_writer_ = std::move(attitude).value();
  auto history = bus_.attitude_history_writer();
  if (!history.ok()) return history.status();
  history_writer_ = std::move(history).value();
  auto survey = bus_.writer<transport::SurveyStationMsg>();
  if (!survey.ok()) return survey.status();
  survey_writer_ = std::move(survey).value();
  auto health = bus_.writer<transport::ServiceHealthMsg>();
  if (!health.ok()) return health.status();
  health_writer_ = std::move(health).value();
  if (core::Status restored = restore_journal(); !restored.ok()) return restored;

  // Calibrations first, so that a durable calibration is in place before the first sample.
  // With an allow-list, the bus filters below the handlers: the samples and calibrations of
  // other tools never take an instance of the readers, so a flood of ids cannot fill them.
  auto calibrations = subscribe_served<transport::MagCalibrationMsg>(
      [this](const transport::MagCalibrationMsg& msg, const transport::ReceiveInfo&) {
        on_calibration(msg);
      },
      [this](const std::string& tool_id) {
        logger_->debug("calibration of '{}' ignored: tool not served", tool_id);
      });
  if (!calibrations.ok()) return calibrations.status();
  calibration_subscription_ = std::move(calibrations).value();
  // The rig's depth (durable: the current one arrives at once), to give stations their depth.
  auto depth = bus_.subscribe<transport::RigDepthMsg>(
      [this](const transport::RigDepthMsg& msg, const transport::ReceiveInfo&) {
        if (msg.well_id != config_.well_id) return;
        const std::lock_guard<std::mutex> lock(mutex_);
        depth_ = msg;
      });
  if (!depth.ok()) return depth.status();
  depth_subscription_ = std::move(depth).value();
  auto samples = subscribe_served<transport::RawSampleMsg>(
      [this](const transport::RawSampleMsg& msg, const transport::ReceiveInfo&) {
        on_raw_sample(msg);
      },
      [this](const std::string& tool_id) { on_refused_sample(tool_id); });
  if (!samples.ok()) return samples.status();
  sample_subscription_ = std::move(samples).value();

  health_thread_ = std::thread([this] { health_loop(); });
  logger_->info("serving {} with model {}, reference {}; a tool idle for {} ms is released",
                config_.tools.empty()
                    ? std::string("every tool")
                    : "the " + std::to_string(config_.tools.size()) + " allowed tools",
                core::to_string(config_.solver.model), reference_->describe(),
                config_.tool_idle_timeout.count());
  return {};
}

core::Status SolverService::restore_journal() {
  if (config_.journal_path.empty()) {
    logger_->info(
        "no solution journal (solver.journal): a solution delivered to some readers but not yet "
        "to the gateway when this process dies is not logged");
    return {};
  }
  SolutionJournal::Recovery recovery;
  auto journal =
      SolutionJournal::open(config_.journal_path, config_.journal_solutions,
                            config_.tool_idle_timeout, runtime::wall_clock_ns(), recovery);
  if (!journal.ok()) return journal.status();
  std::uint64_t written = 0, not_served = 0, refused = 0;
  std::set<std::string> tools;
  for (const transport::AttitudeMsg& solution : recovery.solutions) {
    if (!runtime::check_tool_id(solution.tool_id).ok() ||
        (!config_.tools.empty() && config_.tools.count(solution.tool_id) == 0)) {
      ++not_served;  // a tool this solver no longer serves
      continue;
    }
    if (history_writer_->write(solution).ok()) {
      ++written;
      tools.insert(solution.tool_id);
    } else {
      ++refused;
    }
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    journal_ = std::move(journal).value();
    counters_.journal_recovered = written;
    counters_.journal_cut = recovery.cut;
    counters_.journal_expired = recovery.expired + not_served;
    counters_.history_errors += refused;
    // Their instances are released like those of any tool that goes quiet.
    const auto now = std::chrono::steady_clock::now();
    for (const std::string& tool_id : tools) {
      tools_.emplace(tool_id, ToolState(config_)).first->second.last_sample = now;
    }
  }
  logger_->info(
      "solution journal {} ({} slots): {} solutions of {} tools from before put in the kept "
      "history; {} slots cut by the last stop, {} older than {} ms or of tools not served, {} "
      "refused by the history{}",
      config_.journal_path, config_.journal_solutions, written, tools.size(), recovery.cut,
      recovery.expired + not_served, config_.tool_idle_timeout.count(), refused,
      recovery.resized ? "; the file had another size and was made anew" : "");
  return {};
}

void SolverService::stop() {
  {
    const std::lock_guard<std::mutex> lock(health_mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  health_wakeup_.notify_all();
  // Subscriptions first: their destructors wait for a running handler.
  sample_subscription_.reset();
  calibration_subscription_.reset();
  depth_subscription_.reset();
  if (health_thread_.joinable()) health_thread_.join();
  if (health_writer_) publish_health();
  // Solutions still in flight would leave with the writer.
  if (attitude_writer_ && !attitude_writer_->wait_for_acknowledgments(std::chrono::seconds(2))) {
    logger_->warn("the last solutions were not acknowledged by every reader within 2 s");
  }
  const SolverCounters c = counters();
  logger_->info("stopped: {} samples received, {} solutions, {} rejected, {} unknown-tool samples",
                c.samples_received, c.solutions_published, c.samples_rejected, c.unknown_tools);
  const std::string detail = health_detail();
  logger_->info("at stop:{}", detail.substr(detail.find(" raw_missing=")));
}

SolverCounters SolverService::counters() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

std::string SolverService::health_detail() const {
  const SolverCounters c = counters();
  std::ostringstream out;
  out << "tools_active=" << active_tools() << " tools_released=" << c.tools_released
      << " unknown_tools=" << c.unknown_tools << " sequence_gaps=" << c.sequence_gaps
      << " out_of_order=" << c.out_of_order << " survey_stations=" << c.survey_stations
      << " calibrations_applied=" << c.calibrations_applied
      << " calibrations_refused=" << c.calibrations_refused
      << " publish_errors=" << c.publish_errors << " history_errors=" << c.history_errors
      << " invalid_tool_ids=" << c.invalid_tool_ids
      << " reference=" << (reference_.ok() ? reference_->describe() : "invalid")
      << " reference_unavailable=" << c.reference_unavailable
      << " reference_evaluations=" << c.reference_evaluations
      << " sequence_restarts=" << c.sequence_restarts;
  if (!config_.journal_path.empty()) {
    out << " journal_recovered=" << c.journal_recovered << " journal_cut=" << c.journal_cut
        << " journal_expired=" << c.journal_expired << " journal_errors=" << c.journal_errors;
  }
  const std::lock_guard<std::mutex> lock(mutex_);
  // Which raw sequences never reached the solver, and which it solved but could not publish: a
  // reader's gap inside these is not the link between the solver and that reader.
  const std::string raw = raw_gaps_.describe(kRangesReported);
  const std::string unpublished =
      messages::SequenceGaps::describe_tracks(unpublished_, kRangesReported);
  out << " raw_missing=" << raw_gaps_.missing() << " raw_gaps=" << (raw.empty() ? "none" : raw)
      << " unpublished=" << (unpublished.empty() ? "none" : unpublished);
  if (config_.ownership_strength) {
    out << " ownership_strength=" << *config_.ownership_strength;
  }
  if (attitude_writer_) out << " attitude_writer=" << transport::to_string(attitude_writer_->id());
  return out.str();
}

SolverService::ToolState& SolverService::tool_state(const std::string& tool_id) {
  auto it = tools_.find(tool_id);
  if (it == tools_.end()) {
    it = tools_.emplace(tool_id, ToolState(config_)).first;
    logger_->info("tool '{}': first sample, served ({} active)", tool_id, tools_.size());
  }
  return it->second;
}

std::size_t SolverService::active_tools() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return tools_.size();
}

std::size_t SolverService::release_idle_tools(std::chrono::steady_clock::time_point now) {
  std::vector<std::string> released;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = tools_.begin(); it != tools_.end();) {
      if (now - it->second.last_sample < config_.tool_idle_timeout) {
        ++it;
        continue;
      }
      released.push_back(it->first);
      // What the tool left in the sequence tracking goes with it: a tool back after the timeout
      // starts a new track (a gap across the silence would be no link's fault).
      raw_gaps_.forget(it->first);
      unpublished_.erase(it->first);
      it = tools_.erase(it);
      ++counters_.tools_released;
    }
  }
  // A sample arriving meanwhile serves the tool again from scratch; if its solution is written
  // before the unregistration, readers get it and then see the instance go, and the next
  // solution brings it back: nothing is lost.
  for (const std::string& tool_id : released) {
    unregister_tool(tool_id);
    logger_->info("tool '{}': no sample for {} ms, released", tool_id,
                  config_.tool_idle_timeout.count());
  }
  return released.size();
}

void SolverService::unregister_tool(const std::string& tool_id) {
  transport::AttitudeMsg attitude;
  attitude.tool_id = tool_id;
  transport::SurveyStationMsg station;
  station.tool_id = tool_id;
  for (const core::Status& status : {attitude_writer_->unregister_instance(attitude),
                                     history_writer_->unregister_instance(attitude),
                                     survey_writer_->unregister_instance(station)}) {
    if (status.ok()) continue;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.publish_errors;
    logger_->error("tool '{}': not released on the bus: {}", tool_id, status.message());
  }
}

void SolverService::on_refused_sample(const std::string& tool_id) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.samples_received;
  if (refuse_tool_id(tool_id, "a raw sample")) return;
  reject_unknown_tool(tool_id);
}

void SolverService::reject_unknown_tool(const std::string& tool_id) {
  const std::uint64_t count = ++counters_.unknown_tools;
  if (unknown_logged_.size() < kUnknownToolsLogged && unknown_logged_.insert(tool_id).second) {
    logger_->warn("samples of tool '{}' dropped: not in the served tools (solver.tools)", tool_id);
  } else if (count % kUnknownToolsLogEvery == 0) {
    logger_->warn("{} samples of tools not served dropped so far", count);
  }
}

bool SolverService::refuse_tool_id(const std::string& tool_id, const char* what) {
  const core::Status valid = runtime::check_tool_id(tool_id);
  if (valid.ok()) return false;
  // Counted always, logged for the first few: a hostile peer must not flood the log either.
  if (++counters_.invalid_tool_ids <= kInvalidToolIdsLogged) {
    logger_->warn("{} refused: {}", what, valid.message());
  }
  return true;
}

void SolverService::on_calibration(const transport::MagCalibrationMsg& msg) {
  auto calibration = to_mag_calibration(msg);
  const std::lock_guard<std::mutex> lock(mutex_);
  if (refuse_tool_id(msg.tool_id, "a calibration")) return;
  if (!calibration.ok()) {
    ++counters_.calibrations_refused;
    logger_->error("refused a calibration: {}",
                   runtime::escape_for_log(calibration.status().message()));
    return;
  }
  if (!config_.tools.empty() && config_.tools.count(msg.tool_id) == 0) {
    logger_->debug("calibration of '{}' ignored: tool not served", msg.tool_id);
    return;
  }
  calibrations_.insert_or_assign(msg.tool_id, std::move(calibration).value());
  ++counters_.calibrations_applied;
  logger_->info("tool '{}': calibration '{}' applied", msg.tool_id,
                runtime::escape_for_log(msg.method));
}

void SolverService::on_raw_sample(const transport::RawSampleMsg& sample) {
  std::optional<transport::AttitudeMsg> attitude;
  std::optional<transport::SurveyStationMsg> station;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.samples_received;
    if (refuse_tool_id(sample.tool_id, "a raw sample")) return;
    if (!config_.tools.empty() && config_.tools.count(sample.tool_id) == 0) {
      reject_unknown_tool(sample.tool_id);
      return;
    }
    ToolState& tool = tool_state(sample.tool_id);
    tool.last_sample = std::chrono::steady_clock::now();
    track_raw_sequence(sample);

    // The sample's own gain converts counts when the tool has no calibration; a gain that is
    // unusable makes the field non-finite, which the core flags.
    const auto known = calibrations_.find(sample.tool_id);
    const core::MagCalibration calibration =
        known != calibrations_.end() ? known->second
        : usable_gain(sample.mag_counts_per_gauss)
            ? core::MagCalibration::from_gain(sample.mag_counts_per_gauss)
            : core::MagCalibration::from_gain(std::numeric_limits<double>::quiet_NaN());
    const core::SensorReading reading = to_sensor_reading(sample, calibration, config_.mounting);
    // The reference of the sample's UTC day, evaluated once per tool and day.
    const std::uint64_t evaluations = tool.reference.evaluations();
    const common::DayReference& day = tool.reference.at(*reference_, sample.t_sample_ns);
    counters_.reference_evaluations += tool.reference.evaluations() - evaluations;
    const core::SolverConfig solver = common::with_reference(config_.solver, day);
    core::AttitudeSolution solution = core::solve_attitude(reading, solver);
    common::apply_site_reference(solution, day);
    if (day.unavailable) {
      if (counters_.reference_unavailable++ == 0) {
        logger_->warn(
            "tool '{}': sample dated outside the reference model's validity: "
            "flagged reference_unavailable",
            sample.tool_id);
      }
    }
    if (solution.inclination_deg) tool.selector.apply(solution);

    const bool invalid =
        (solution.qc & (core::kQcInvalidatingMask | core::kQcMagneticInvalidatingMask)) != 0;
    if (invalid) {
      ++counters_.samples_rejected;
      logger_->debug("tool '{}' sequence {}: rejected ({})", sample.tool_id, sample.sequence,
                     core::qc_to_string(solution.qc));
    }
    if ((solution.qc & kSuspectMask) != 0) ++counters_.qc_flagged;
    attitude = to_attitude_msg(solution, sample);
    attitude->reference_source = day.source;
    // Journaled before it is written: whatever a reader gets, a restarted solver still has.
    if (journal_ && !journal_->append(*attitude, runtime::wall_clock_ns())) {
      if (++counters_.journal_errors <= kHistoryErrorsLogged) {
        logger_->error("tool '{}' sequence {}: attitude not journaled (does not fit a slot)",
                       sample.tool_id, sample.sequence);
      }
    }

    if (config_.survey_enabled) {
      const auto gravity = gravity_vector(reading, solution);
      const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(transport::kUndefined);
      const bool usable = gravity && !invalid;
      const auto window = tool.detector.push(sample.t_sample_ns, usable ? *gravity : nan3,
                                             usable ? reading.field_nT : nan3);
      if (window) {
        // The window ends on this sample: the day's reference is the station's.
        core::SurveyStation averaged = core::make_survey_station(*window, solver);
        common::apply_site_reference(averaged.attitude, day);
        station = to_survey_station_msg(averaged, sample.tool_id);
        station->attitude.reference_source = day.source;
        // The bit does not move while the tool is still: the newest depth is the station's.
        if (depth_ && std::isfinite(depth_->bit_depth_m)) {
          station->measured_depth_m = depth_->bit_depth_m - config_.sensor_offset_m;
        }
        ++counters_.survey_stations;
      }
    }
  }
  // Publishing outside the lock: a slow writer must not hold up calibrations or health.
  if (const core::Status status = attitude_writer_->write(*attitude); status.ok()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.solutions_published;
  } else {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.publish_errors;
    add_unpublished(sample.tool_id, sample.sequence);
    logger_->error("tool '{}' sequence {}: attitude not published: {}", sample.tool_id,
                   sample.sequence, status.message());
  }
  // Then into the kept history, after the live write so that it adds nothing to the latency.
  if (const core::Status status = history_writer_->write(*attitude); !status.ok()) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (++counters_.history_errors <= kHistoryErrorsLogged) {
      logger_->error("tool '{}' sequence {}: attitude not kept in the history: {}", sample.tool_id,
                     sample.sequence, status.message());
    }
  }
  if (station) {
    if (const core::Status status = survey_writer_->write(*station); !status.ok()) {
      const std::lock_guard<std::mutex> lock(mutex_);
      ++counters_.publish_errors;
      logger_->error("tool '{}': survey station not published: {}", sample.tool_id,
                     status.message());
    } else {
      logger_->info("tool '{}': survey station of {} samples, inc {:.2f} az {:.2f}, md {:.2f} m",
                    sample.tool_id, station->sample_count, station->attitude.inclination_deg,
                    station->attitude.azimuth_magnetic_deg, station->measured_depth_m);
    }
  }
}

void SolverService::track_raw_sequence(const transport::RawSampleMsg& sample) {
  const messages::SequenceTrack* before = raw_gaps_.track(sample.tool_id);
  const std::uint64_t last = before ? before->last_sequence : 0;
  switch (raw_gaps_.observe(sample.tool_id, sample.sequence, sample.t_sample_ns,
                            runtime::wall_clock_ns())) {
    case messages::SequenceEvent::kFirst:
    case messages::SequenceEvent::kNext:
      break;
    case messages::SequenceEvent::kGapOpened:
      counters_.sequence_gaps += sample.sequence - last - 1;
      logger_->warn("tool '{}': raw samples {}-{} never received", sample.tool_id, last + 1,
                    sample.sequence - 1);
      break;
    case messages::SequenceEvent::kGapFilled:
      ++counters_.out_of_order;
      logger_->info("tool '{}': raw sample {} arrived late (its gap shrinks)", sample.tool_id,
                    sample.sequence);
      break;
    case messages::SequenceEvent::kRestart:
      ++counters_.out_of_order;
      ++counters_.sequence_restarts;
      logger_->warn(
          "tool '{}': sequence {} after {}, sampled later: the tool's numbering restarted",
          sample.tool_id, sample.sequence, last);
      break;
    case messages::SequenceEvent::kDuplicate:
      ++counters_.out_of_order;
      logger_->warn("tool '{}': sequence {} after {}, sampled earlier: a duplicate", sample.tool_id,
                    sample.sequence, last);
      break;
  }
}

void SolverService::add_unpublished(const std::string& tool_id, std::uint64_t sequence) {
  std::vector<messages::SequenceGap>& ranges = unpublished_[tool_id].gaps;
  if (!ranges.empty() && ranges.back().last + 1 == sequence) {
    ranges.back().last = sequence;
  } else {
    ranges.push_back({sequence, sequence, 0, 0, runtime::wall_clock_ns()});
  }
}

void SolverService::publish_health() {
  const SolverCounters c = counters();
  transport::ServiceHealthMsg msg;
  msg.service = config_.instance_name;
  msg.t_report_ns = runtime::wall_clock_ns();
  msg.samples_received = c.samples_received;
  msg.samples_rejected = c.samples_rejected;
  msg.solutions_published = c.solutions_published;
  msg.qc_flagged = c.qc_flagged;
  msg.unknown_tools = c.unknown_tools;
  msg.detail = health_detail();
  if (const core::Status status = health_writer_->write(msg); !status.ok()) {
    logger_->warn("health report not published: {}", status.message());
  }
}

void SolverService::health_loop() {
  // Idle tools are looked for a few times per timeout (at most every second), so one is
  // released within a quarter of the timeout after it is due.
  const auto sweep_period = std::clamp<std::chrono::steady_clock::duration>(
      config_.tool_idle_timeout / 4, std::chrono::milliseconds(1), std::chrono::seconds(1));
  auto next_health = std::chrono::steady_clock::now() + config_.health_interval;
  auto next_sweep = std::chrono::steady_clock::now() + sweep_period;
  std::unique_lock<std::mutex> lock(health_mutex_);
  while (!stopping_) {
    if (health_wakeup_.wait_until(lock, std::min(next_health, next_sweep),
                                  [this] { return stopping_; })) {
      break;
    }
    lock.unlock();
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_sweep) {
      release_idle_tools(now);
      next_sweep = now + sweep_period;
    }
    if (now >= next_health) {
      publish_health();
      next_health += config_.health_interval;
      if (next_health < now) next_health = now + config_.health_interval;
    }
    lock.lock();
  }
}

}  // namespace mwd::solver
