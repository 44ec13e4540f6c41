#pragma once
// The solver service: raw samples in, attitude and survey stations out, for any number of
// tools at once. It applies each tool's magnetometer calibration (from the bus, whose topic is
// durable, or from a file at start; else the sample's gain), solves with the configured model
// and reference field, keeps a toolface selector (hysteresis) and a static-survey detector per
// tool, and publishes its counters on the health topic.
//
// Every sample of a served tool gives exactly one attitude message, flagged when the reading
// was invalid (its angles then undefined), so downstream logs hold every sample. Samples of a
// tool that is not served (the allow-list `tools`) are counted and dropped, logged for the first
// few, and give no attitude, no state and no instance.
//
// Tools come and go: a tool with no raw sample for tool_idle_timeout is released, its state
// erased and its instances released on the attitude and survey writers, so that neither this
// process nor any reader holds what thousands of past tools left behind. A tool that comes back
// is served from scratch (its calibration stays: calibrations are kept apart from tool state).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <spdlog/logger.h>

#include "mwd/common/site_reference.hpp"
#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/mag_calibration.hpp"
#include "mwd/core/survey_detector.hpp"
#include "mwd/messages/sequence_gaps.hpp"
#include "mwd/solver/message_conversion.hpp"
#include "mwd/solver/solution_journal.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::solver {

struct SolverServiceConfig {
  // solver.reference holds the typed-in reference values; declination_typed says whether its
  // declination was given. With a site, a geomagnetic model gives the values not typed, at each
  // sample's UTC date (common::SiteReference).
  core::SolverConfig solver;
  bool declination_typed = false;
  std::optional<common::ReferenceSite> reference_site;
  double toolface_hysteresis_deg = 0.25;
  SensorMounting mounting;
  // The tools served (the rig's allow-list); empty: every tool that appears.
  std::set<std::string> tools;
  // A tool with no raw sample for this long is released (see above). Ten minutes: far longer
  // than any pause of a working tool at 1-100 Hz and than the attitude writer's kept history
  // (500 solutions), short enough that a rig changing tools all day holds only a few.
  std::chrono::milliseconds tool_idle_timeout{std::chrono::minutes(10)};
  // Calibrations known at start (from files), per tool; a calibration from the bus replaces one.
  std::map<std::string, core::MagCalibration> calibrations;
  bool survey_enabled = true;
  core::StillnessConfig stillness;
  // Survey depth: a station's measured depth is the rig's bit depth (topic mwd/rig_depth, this
  // well's) less the survey sensor's distance behind the bit. No depth yet: NaN.
  std::string well_id = "well-1";
  double sensor_offset_m = 0.0;
  std::chrono::milliseconds health_interval{1000};
  std::string instance_name = "mwd-solver";
  // The bus's ownership strength (a hot standby, docs/RIG.md): reported in the health detail
  // with the attitude writer's id, so a reader can tell which solver owns a tool.
  std::optional<std::uint32_t> ownership_strength;
  // The solution journal (solution_journal.hpp): a file that keeps the newest solutions across a
  // kill, read back into the kept history at start. Empty: none (a solution that had reached
  // another reader but not the gateway when the solver died is not logged). One per solver.
  std::string journal_path;
  // Its slots: 65536 (16 MiB) holds the whole kept history (500 solutions per tool) of up to
  // 131 tools. Entries older than tool_idle_timeout are not read back.
  std::size_t journal_solutions = 65536;
};

struct SolverCounters {
  std::uint64_t samples_received = 0;
  std::uint64_t samples_rejected = 0;  // invalid readings: attitude published, angles undefined
  std::uint64_t solutions_published = 0;
  std::uint64_t qc_flagged = 0;         // solutions with a field, dip or hemisphere flag
  std::uint64_t unknown_tools = 0;      // samples of tools not served (not in the allow-list)
  std::uint64_t tools_released = 0;     // tools released after tool_idle_timeout without samples
  std::uint64_t sequence_gaps = 0;      // samples skipped between consecutive sequence numbers
  std::uint64_t out_of_order = 0;       // a sequence number not above the tool's last one
  std::uint64_t sequence_restarts = 0;  // of those, a tool's numbering starting again
  std::uint64_t survey_stations = 0;
  std::uint64_t calibrations_applied = 0;
  std::uint64_t calibrations_refused = 0;
  std::uint64_t publish_errors = 0;
  // Attitudes published live but refused by the kept-history writer (a catching-up reader
  // would not find them there).
  std::uint64_t history_errors = 0;
  // Samples and calibrations refused for their tool id (empty, too long, not printable ASCII).
  std::uint64_t invalid_tool_ids = 0;
  // Samples dated where the reference model has no value (flagged reference_unavailable).
  std::uint64_t reference_unavailable = 0;
  // Evaluations of the reference model (one per tool and UTC day, not per sample).
  std::uint64_t reference_evaluations = 0;
  // The journal: solutions read back at start into the kept history; slots an append cut short
  // at the last stop (checksum) and entries too old to read back; solutions not journaled (their
  // strings too long for a slot).
  std::uint64_t journal_recovered = 0;
  std::uint64_t journal_cut = 0;
  std::uint64_t journal_expired = 0;
  std::uint64_t journal_errors = 0;
};

class SolverService {
 public:
  SolverService(transport::MessageBus& bus, SolverServiceConfig config,
                std::shared_ptr<spdlog::logger> logger);
  ~SolverService();
  SolverService(const SolverService&) = delete;
  SolverService& operator=(const SolverService&) = delete;

  // Creates the writers and subscriptions and starts the health reports. Fails when the bus
  // cannot create an endpoint, or (kInvalidArgument) on a reference the config cannot give.
  core::Status start();
  // Stops deliveries, publishes a last health report. Idempotent; the destructor calls it.
  void stop();

  SolverCounters counters() const;
  std::string health_detail() const;

  // One sample, as a subscription delivers it (public for tests that bypass the bus).
  void on_raw_sample(const transport::RawSampleMsg& sample);
  void on_calibration(const transport::MagCalibrationMsg& calibration);
  // Releases the tools whose last raw sample is tool_idle_timeout or more before `now`; returns
  // how many. The health thread calls it; public for tests that choose the time.
  std::size_t release_idle_tools(std::chrono::steady_clock::time_point now);
  std::size_t active_tools() const;

 private:
  struct ToolState {
    explicit ToolState(const SolverServiceConfig& config)
        : selector(config.solver.toolface_switch_deg, config.toolface_hysteresis_deg),
          detector(config.stillness) {}
    core::ToolfaceSelector selector;
    core::StaticSurveyDetector detector;
    common::DailyReference reference;
    std::chrono::steady_clock::time_point last_sample;
  };

  ToolState& tool_state(const std::string& tool_id);
  // Counts and (the first kInvalidToolIdsLogged times) logs a tool id that check_tool_id
  // refuses; true when refused. Called with mutex_ held.
  bool refuse_tool_id(const std::string& tool_id, const char* what);
  static constexpr std::uint64_t kInvalidToolIdsLogged = 10;
  static constexpr std::uint64_t kHistoryErrorsLogged = 10;
  // Counts a sample of a tool not served; logs the first kUnknownToolsLogged tools and then one
  // line per kUnknownToolsLogEvery samples (no memory per tool: a flood of ids must not grow
  // it). Called with mutex_ held.
  void reject_unknown_tool(const std::string& tool_id);
  static constexpr std::size_t kUnknownToolsLogged = 10;
  static constexpr std::uint64_t kUnknownToolsLogEvery = 10000;
  // A sample the bus's allow-list filter refused: counted as a sample of a tool not served.
  void on_refused_sample(const std::string& tool_id);
  // With an allow-list, the bus filters below the handler: other tools' samples never take an
  // instance of the reader, so a flood of ids cannot fill its limit; `refused` sees each.
  template <typename Msg>
  core::Result<std::unique_ptr<transport::Subscription>> subscribe_served(
      transport::Handler<Msg> handler, std::function<void(const std::string&)> refused) {
    if (config_.tools.empty()) return bus_.subscribe<Msg>(std::move(handler));
    return bus_.subscribe<Msg>(std::move(handler), {config_.tools, std::move(refused)});
  }
  // Unregisters a released tool's instances on the solver's keyed writers.
  void unregister_tool(const std::string& tool_id);
  // Opens the journal and writes what it kept into the kept history (before any live write, so
  // that a gateway catching up from this solver finds the dead one's last solutions).
  core::Status restore_journal();
  void publish_health();
  void health_loop();
  // With mutex_ held: a raw sample's sequence into raw_gaps_ (counted, logged); an attitude that
  // could not be published into unpublished_.
  void track_raw_sequence(const transport::RawSampleMsg& sample);
  void add_unpublished(const std::string& tool_id, std::uint64_t sequence);
  static constexpr std::size_t kRangesReported = 20;

  transport::MessageBus& bus_;
  const SolverServiceConfig config_;
  std::shared_ptr<spdlog::logger> logger_;
  // From the config; a config validate_solver_config refuses makes start() fail.
  core::Result<common::SiteReference> reference_;

  std::unique_ptr<transport::Writer<transport::AttitudeMsg>> attitude_writer_;
  // The same attitudes, kept deep on a topic of their own (kAttitudeHistoryTopic): only a
  // catching-up reader matches it, so the live topic stays light.
  std::unique_ptr<transport::Writer<transport::AttitudeMsg>> history_writer_;
  std::unique_ptr<transport::Writer<transport::SurveyStationMsg>> survey_writer_;
  std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>> health_writer_;
  std::unique_ptr<transport::Subscription> calibration_subscription_;
  std::unique_ptr<transport::Subscription> sample_subscription_;
  std::unique_ptr<transport::Subscription> depth_subscription_;
  std::unique_ptr<SolutionJournal> journal_;  // appended with mutex_ held

  mutable std::mutex mutex_;  // guards tools_, counters_, unknown_logged_, the gaps below
  std::map<std::string, ToolState> tools_;
  // Calibrations from the config and the bus, per served tool: they outlive a tool's release.
  std::map<std::string, core::MagCalibration> calibrations_;
  messages::SequenceGaps raw_gaps_;  // raw sequences never received, per tool
  std::map<std::string, messages::SequenceTrack> unpublished_;  // attitudes not published
  std::set<std::string> unknown_logged_;                        // at most kUnknownToolsLogged
  SolverCounters counters_;
  std::optional<transport::RigDepthMsg> depth_;  // the newest of config_.well_id

  std::mutex health_mutex_;
  std::condition_variable health_wakeup_;
  bool stopping_ = false;
  std::thread health_thread_;
};

}  // namespace mwd::solver
