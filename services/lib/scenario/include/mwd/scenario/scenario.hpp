#pragma once
// A simulator scenario: the Earth field, the sensors' errors, the sample rate and, per tool,
// an attitude program. Parsed from YAML (format in services/acquisition/README.md; examples
// in deploy/scenarios/). Deterministic: the true attitude of a sample depends only on the
// scenario, the tool and the sample's sequence number (time = sequence / rate_hz), and the
// sensor noise only on the seed, the tool id and the sequence of samples taken before it.
//
// Failures: load/parse fail with a Status naming the file and the key (kIoError: file cannot
// be read; kParseError: not YAML; kInvalidArgument: an unknown key, a wrong type, a value out
// of its range, an empty tool list, a duplicate tool id, a program with no duration).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/core/sensor_simulator.hpp"
#include "mwd/core/status.hpp"

namespace mwd::scenario {

// One piece of an attitude program. A hold segment reaches its attitude by a linear ramp of
// ramp_s seconds from where the previous segment ended (inclination linearly, azimuth and
// toolface along the shorter way round), then stays there hold_s seconds. A spin segment
// ramps to (inclination, azimuth, toolface_from) the same way, then turns the toolface from
// toolface_from to toolface_to at rate_deg_s (more than a full turn is allowed: 0 -> 720).
struct AttitudeSegment {
  enum class Kind { kHold, kSpin };
  Kind kind = Kind::kHold;
  double inclination_deg = 0.0;
  double azimuth_deg = 0.0;   // magnetic
  double toolface_deg = 0.0;  // hold: the toolface; spin: toolface_from
  double ramp_s = 0.0;
  double hold_s = 0.0;           // kHold
  double toolface_to_deg = 0.0;  // kSpin
  double rate_deg_s = 0.0;       // kSpin, > 0

  double spin_s() const;
  double duration_s() const { return ramp_s + hold_s + spin_s(); }
};

enum class AtEnd { kLoop, kStop, kHold };

struct ToolProgram {
  std::string tool_id;
  std::vector<AttitudeSegment> segments;
  AtEnd at_end = AtEnd::kLoop;

  double duration_s() const;
};

struct Scenario {
  std::string origin;  // the file (or "embedded demo scenario"), for messages
  double rate_hz = 10.0;
  std::uint64_t seed = 1;
  core::EarthField earth;
  double declination_deg = 0.0;   // carried for the reference; the simulator works magnetic
  double temperature_c = 25.0;    // reported with every sample
  core::SensorErrorModel errors;  // its seed is replaced per tool (errors_for_tool)
  std::vector<ToolProgram> tools;

  const ToolProgram* find_tool(const std::string& tool_id) const;
};

core::Result<Scenario> parse_scenario(const YAML::Node& root, const std::string& origin);
core::Result<Scenario> load_scenario_text(const std::string& text, const std::string& origin);
core::Result<Scenario> load_scenario_file(const std::string& path);

// deploy/scenarios/demo.yaml, compiled into the library.
std::string_view embedded_demo_scenario();
core::Result<Scenario> load_embedded_demo_scenario();

// The program's attitude t_s seconds after its start; nullopt once a kStop program ended.
// Azimuth and toolface come back in [0, 360).
std::optional<core::TrueAttitude> attitude_at(const ToolProgram& program, double t_s);

// Time of a sample relative to the program start: sequence / rate_hz.
double sample_time_s(const Scenario& scenario, std::uint64_t sequence);

// The true attitude of tool_id's sample `sequence`; nullopt for an unknown tool or a sample
// after a stopped program's end.
std::optional<core::TrueAttitude> true_attitude_at(const Scenario& scenario,
                                                   const std::string& tool_id,
                                                   std::uint64_t sequence);

// The scenario's error model with the noise seed of one tool (mixed from the scenario's seed
// and the tool id, so selecting a subset of tools does not change any tool's samples).
core::SensorErrorModel errors_for_tool(const Scenario& scenario, const std::string& tool_id);

}  // namespace mwd::scenario
