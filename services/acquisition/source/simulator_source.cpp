#include "mwd/acquisition/simulator_source.hpp"

#include <cmath>
#include <cstdio>

namespace mwd::acquisition {

transport::RawSampleMsg to_raw_sample(const core::SimulatedSample& sample,
                                      const core::SensorErrorModel& errors, double temperature_c) {
  transport::RawSampleMsg msg;
  msg.gravity_sensor = transport::GravitySensor::kInclinometer;
  msg.alpha_x_deg = sample.inclinometer.alpha_x_deg;
  msg.alpha_y_deg = sample.inclinometer.alpha_y_deg;
  msg.inclinometer_status = core::kSensorOk;
  for (int axis = 0; axis < 3; ++axis) {
    msg.mag_counts[static_cast<std::size_t>(axis)] = sample.mag_counts[axis];
  }
  msg.mag_counts_per_gauss = errors.mag_counts_per_gauss;
  msg.magnetometer_status = sample.mag_overflow ? core::kMagnetometerOverflow : core::kSensorOk;
  msg.temperature_c = temperature_c;
  return msg;
}

SimulatorSource::SimulatorSource(std::shared_ptr<const scenario::Scenario> scenario,
                                 const scenario::ToolProgram* program, std::int64_t start_ns)
    : scenario_(std::move(scenario)),
      program_(program),
      start_ns_(start_ns),
      simulator_(scenario_->earth, scenario::errors_for_tool(*scenario_, program->tool_id)) {}

core::Result<std::unique_ptr<SimulatorSource>> SimulatorSource::create(
    std::shared_ptr<const scenario::Scenario> scenario, const std::string& tool_id,
    std::int64_t start_ns) {
  if (!scenario) return core::Status{core::StatusCode::kInvalidArgument, "no scenario"};
  const scenario::ToolProgram* program = scenario->find_tool(tool_id);
  if (program == nullptr) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        scenario->origin + ": no tool '" + tool_id + "' in the scenario"};
  }
  return std::unique_ptr<SimulatorSource>(
      new SimulatorSource(std::move(scenario), program, start_ns));
}

core::Result<std::optional<transport::RawSampleMsg>> SimulatorSource::read(
    std::uint64_t sequence, std::int64_t /*tick_wall_ns*/) {
  if (sequence != next_sequence_) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "simulated tool " + program_->tool_id + ": asked for sample " +
                            std::to_string(sequence) + ", expected " +
                            std::to_string(next_sequence_)};
  }
  const auto attitude = attitude_at(*program_, scenario::sample_time_s(*scenario_, sequence));
  if (!attitude) return std::optional<transport::RawSampleMsg>{};
  transport::RawSampleMsg msg =
      to_raw_sample(simulator_.sample(*attitude), simulator_.errors(), scenario_->temperature_c);
  msg.tool_id = program_->tool_id;
  msg.sequence = sequence;
  msg.t_sample_ns =
      start_ns_ +
      static_cast<std::int64_t>(std::llround(scenario::sample_time_s(*scenario_, sequence) * 1e9));
  ++next_sequence_;
  return std::optional<transport::RawSampleMsg>{std::move(msg)};
}

core::Result<std::vector<std::unique_ptr<SampleSource>>> make_simulator_sources(
    const std::shared_ptr<const scenario::Scenario>& scenario,
    const std::vector<std::string>& tools, std::int64_t start_ns) {
  std::vector<std::string> ids = tools;
  if (ids.empty()) {
    for (const auto& tool : scenario->tools) ids.push_back(tool.tool_id);
  }
  std::vector<std::unique_ptr<SampleSource>> sources;
  for (const auto& id : ids) {
    for (const auto& source : sources) {
      if (source->tool_id() == id) {
        return core::Status{core::StatusCode::kInvalidArgument,
                            "tool '" + id + "' is selected twice"};
      }
    }
    auto source = SimulatorSource::create(scenario, id, start_ns);
    if (!source.ok()) return source.status();
    sources.push_back(std::move(source).value());
  }
  return sources;
}

std::string truth_csv_header() {
  return "tool,sequence,t_sample_ns,inclination_deg,azimuth_magnetic_deg,toolface_deg\n";
}

std::string truth_csv_row(const scenario::Scenario& scenario,
                          const transport::RawSampleMsg& sample) {
  const auto truth = scenario::true_attitude_at(scenario, sample.tool_id, sample.sequence);
  if (!truth) return {};
  char numbers[160];
  std::snprintf(numbers, sizeof numbers, ",%.6f,%.6f,%.6f\n", truth->inclination_deg,
                truth->azimuth_magnetic_deg, truth->toolface_deg);
  return sample.tool_id + "," + std::to_string(sample.sequence) + "," +
         std::to_string(sample.t_sample_ns) + numbers;
}

}  // namespace mwd::acquisition
