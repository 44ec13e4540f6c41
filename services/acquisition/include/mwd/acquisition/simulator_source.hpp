#pragma once
// A simulated tool: core::SensorSimulator driven by one tool's program of a Scenario.
//
// Sample `sequence` is taken at program time sequence / rate_hz, at the attitude
// true_attitude_at(scenario, tool, sequence); its t_sample_ns is the simulated tool clock,
// start_ns + sequence * period (deterministic: a late tick delays the program, it does not
// change it). Samples must be read in sequence order (the noise generator is sequential):
// a sequence other than the next one fails with kInvalidArgument.

#include <memory>
#include <string>
#include <vector>

#include "mwd/acquisition/sample_source.hpp"
#include "mwd/core/sensor_simulator.hpp"
#include "mwd/scenario/scenario.hpp"

namespace mwd::acquisition {

class SimulatorSource final : public SampleSource {
 public:
  // Fails (kInvalidArgument) when the scenario has no tool with this id.
  static core::Result<std::unique_ptr<SimulatorSource>> create(
      std::shared_ptr<const scenario::Scenario> scenario, const std::string& tool_id,
      std::int64_t start_ns);

  const std::string& tool_id() const override { return program_->tool_id; }
  core::Result<std::optional<transport::RawSampleMsg>> read(std::uint64_t sequence,
                                                            std::int64_t tick_wall_ns) override;

 private:
  SimulatorSource(std::shared_ptr<const scenario::Scenario> scenario,
                  const scenario::ToolProgram* program, std::int64_t start_ns);

  std::shared_ptr<const scenario::Scenario> scenario_;
  const scenario::ToolProgram* program_;
  std::int64_t start_ns_;
  core::SensorSimulator simulator_;
  std::uint64_t next_sequence_ = 0;
};

// One SimulatorSource per tool: the tools named (in that order), or every tool of the
// scenario when `tools` is empty. Fails (kInvalidArgument) naming an id the scenario lacks.
core::Result<std::vector<std::unique_ptr<SampleSource>>> make_simulator_sources(
    const std::shared_ptr<const scenario::Scenario>& scenario,
    const std::vector<std::string>& tools, std::int64_t start_ns);

// The truth CSV (--truth-csv): header, and one row per published sample with the attitude
// the simulator used: tool,sequence,t_sample_ns,inclination_deg,azimuth_magnetic_deg,
// toolface_deg (degrees with 6 decimals).
std::string truth_csv_header();
std::string truth_csv_row(const scenario::Scenario& scenario,
                          const transport::RawSampleMsg& sample);

// The message a simulated sample becomes (shared with tests that recompute it).
transport::RawSampleMsg to_raw_sample(const core::SimulatedSample& sample,
                                      const core::SensorErrorModel& errors, double temperature_c);

}  // namespace mwd::acquisition
