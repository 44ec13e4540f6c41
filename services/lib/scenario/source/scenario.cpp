#include "mwd/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "mwd/core/angles.hpp"
#include "mwd/drivers/hmc5843.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::scenario {
namespace {

using core::Status;
using core::StatusCode;

// Above this the "simulated tool" is no longer a sensor model: reject a likely typo.
constexpr double kMaxSimulatorRateHz = 10000.0;

Status invalid(const std::string& message) {
  return {StatusCode::kInvalidArgument, message};
}

std::string line_of(const YAML::Node& node) {
  return " (line " + std::to_string(node.Mark().line + 1) + ")";
}

// A section that must be a map when present.
Status expect_map(const YAML::Node& node, const std::string& where) {
  if (node && !node.IsMap()) return invalid(where + ": expected a map of keys" + line_of(node));
  return {};
}

Status read_finite(const YAML::Node& node, const std::string& key, double& value,
                   const std::string& where, bool required) {
  if (!node[key]) {
    return required ? invalid(where + ": missing required key '" + key + "'") : Status{};
  }
  Status read = runtime::read_optional(node, key, value, where);
  if (!read.ok()) return read;
  if (!std::isfinite(value)) return invalid(where + "." + key + ": must be a finite number");
  return {};
}

Status read_non_negative(const YAML::Node& node, const std::string& key, double& value,
                         const std::string& where, bool required) {
  Status read = read_finite(node, key, value, where, required);
  if (!read.ok()) return read;
  if (value < 0.0) {
    return invalid(where + "." + key + ": must not be negative (got " + std::to_string(value) +
                   ")");
  }
  return {};
}

// A YAML sequence of exactly n finite numbers.
Status read_numbers(const YAML::Node& node, const std::string& key, std::size_t n, double* out,
                    const std::string& where) {
  const YAML::Node child = node[key];
  if (!child) return {};
  if (!child.IsSequence() || child.size() != n) {
    return invalid(where + "." + key + ": expected a list of " + std::to_string(n) + " numbers" +
                   line_of(child));
  }
  for (std::size_t i = 0; i < n; ++i) {
    try {
      out[i] = child[i].as<double>();
    } catch (const YAML::Exception& e) {
      return invalid(where + "." + key + "[" + std::to_string(i) + "]: " + e.msg +
                     line_of(child[i]));
    }
    if (!std::isfinite(out[i])) return invalid(where + "." + key + ": must be finite numbers");
  }
  return {};
}

Status parse_earth(const YAML::Node& node, Scenario& s, const std::string& where) {
  if (!node) return {};
  if (Status st = expect_map(node, where); !st.ok()) return st;
  if (Status st = runtime::reject_unknown_keys(
          node, {"total_field_nT", "dip_deg", "declination_deg", "gravity_g"}, where);
      !st.ok()) {
    return st;
  }
  if (Status st = read_finite(node, "total_field_nT", s.earth.total_field_nT, where, false);
      !st.ok()) {
    return st;
  }
  if (Status st = read_finite(node, "dip_deg", s.earth.dip_deg, where, false); !st.ok()) return st;
  if (Status st = read_finite(node, "declination_deg", s.declination_deg, where, false); !st.ok()) {
    return st;
  }
  if (Status st = read_finite(node, "gravity_g", s.earth.gravity_g, where, false); !st.ok()) {
    return st;
  }
  if (s.earth.total_field_nT <= 0.0 || s.earth.total_field_nT > 1.0e6) {
    return invalid(where + ".total_field_nT: must be in (0, 1e6] nT");
  }
  if (s.earth.dip_deg < -90.0 || s.earth.dip_deg > 90.0) {
    return invalid(where + ".dip_deg: must be in [-90, 90]");
  }
  if (s.declination_deg < -180.0 || s.declination_deg > 180.0) {
    return invalid(where + ".declination_deg: must be in [-180, 180]");
  }
  if (s.earth.gravity_g <= 0.0) return invalid(where + ".gravity_g: must be positive");
  return {};
}

Status parse_inclinometer_errors(const YAML::Node& node, core::SensorErrorModel& e,
                                 const std::string& where) {
  if (!node) return {};
  if (Status st = expect_map(node, where); !st.ok()) return st;
  if (Status st = runtime::reject_unknown_keys(
          node, {"quantize", "lsb_deg", "noise_deg", "bias_deg"}, where);
      !st.ok()) {
    return st;
  }
  if (Status st = runtime::read_optional(node, "quantize", e.quantize_inclinometer, where);
      !st.ok()) {
    return st;
  }
  if (Status st = read_finite(node, "lsb_deg", e.inclinometer_lsb_deg, where, false); !st.ok()) {
    return st;
  }
  if (e.inclinometer_lsb_deg <= 0.0) return invalid(where + ".lsb_deg: must be positive");
  if (Status st = read_non_negative(node, "noise_deg", e.inclinometer_noise_deg, where, false);
      !st.ok()) {
    return st;
  }
  return read_numbers(node, "bias_deg", 2, e.inclinometer_bias_deg.data(), where);
}

Status parse_magnetometer_errors(const YAML::Node& node, core::SensorErrorModel& e,
                                 const std::string& where) {
  if (!node) return {};
  if (Status st = expect_map(node, where); !st.ok()) return st;
  if (Status st = runtime::reject_unknown_keys(node,
                                               {"gain", "counts_per_gauss", "quantize", "noise_nT",
                                                "hard_iron_nT", "soft_iron", "misalignment_deg"},
                                               where);
      !st.ok()) {
    return st;
  }
  if (node["gain"] && node["counts_per_gauss"]) {
    return invalid(where +
                   ": give either gain (an HMC5843 gain code) or counts_per_gauss, "
                   "not both");
  }
  if (node["gain"]) {
    int gain = 0;
    if (Status st = runtime::read_optional(node, "gain", gain, where); !st.ok()) return st;
    auto counts = drivers::hmc5843::counts_per_gauss(gain);
    if (!counts.ok()) return invalid(where + ".gain: " + counts.status().message());
    e.mag_counts_per_gauss = counts.value();
  }
  if (Status st = read_finite(node, "counts_per_gauss", e.mag_counts_per_gauss, where, false);
      !st.ok()) {
    return st;
  }
  if (e.mag_counts_per_gauss <= 0.0) return invalid(where + ".counts_per_gauss: must be positive");
  if (Status st = runtime::read_optional(node, "quantize", e.quantize_magnetometer, where);
      !st.ok()) {
    return st;
  }
  if (Status st = read_non_negative(node, "noise_nT", e.mag_noise_nT, where, false); !st.ok()) {
    return st;
  }
  if (Status st = read_numbers(node, "hard_iron_nT", 3, e.hard_iron_nT.data(), where); !st.ok()) {
    return st;
  }
  if (Status st = read_numbers(node, "misalignment_deg", 3, e.mag_misalignment_deg.data(), where);
      !st.ok()) {
    return st;
  }
  const YAML::Node soft = node["soft_iron"];
  if (soft) {
    if (!soft.IsSequence() || soft.size() != 3) {
      return invalid(where + ".soft_iron: expected 3 rows of 3 numbers" + line_of(soft));
    }
    for (std::size_t row = 0; row < 3; ++row) {
      YAML::Node holder;
      holder["row"] = soft[row];
      double values[3];
      if (Status st = read_numbers(holder, "row", 3, values,
                                   where + ".soft_iron[" + std::to_string(row) + "]");
          !st.ok()) {
        return st;
      }
      for (std::size_t col = 0; col < 3; ++col) e.soft_iron(row, col) = values[col];
    }
  }
  return {};
}

Status parse_segment(const YAML::Node& node, AttitudeSegment& seg, const std::string& where) {
  if (!node.IsMap()) return invalid(where + ": expected a map" + line_of(node));
  std::string at = where;
  YAML::Node body = node;
  if (node["spin"]) {
    if (node.size() != 1) {
      return invalid(where + ": a spin segment has only the key 'spin' (its settings go inside)");
    }
    body = node["spin"];
    at = where + ".spin";
    if (!body.IsMap()) return invalid(at + ": expected a map" + line_of(body));
    if (Status st =
            runtime::reject_unknown_keys(body,
                                         {"inclination_deg", "azimuth_deg", "toolface_from_deg",
                                          "toolface_to_deg", "rate_deg_s", "ramp_s"},
                                         at);
        !st.ok()) {
      return st;
    }
    seg.kind = AttitudeSegment::Kind::kSpin;
    if (Status st = read_finite(body, "toolface_from_deg", seg.toolface_deg, at, true); !st.ok()) {
      return st;
    }
    if (Status st = read_finite(body, "toolface_to_deg", seg.toolface_to_deg, at, true); !st.ok()) {
      return st;
    }
    if (Status st = read_finite(body, "rate_deg_s", seg.rate_deg_s, at, true); !st.ok()) return st;
    if (seg.rate_deg_s <= 0.0) return invalid(at + ".rate_deg_s: must be positive");
    if (seg.toolface_to_deg == seg.toolface_deg) {
      return invalid(at + ": toolface_to_deg equals toolface_from_deg (nothing to spin)");
    }
  } else {
    if (Status st = runtime::reject_unknown_keys(
            body, {"inclination_deg", "azimuth_deg", "toolface_deg", "hold_s", "ramp_s"}, at);
        !st.ok()) {
      return st;
    }
    seg.kind = AttitudeSegment::Kind::kHold;
    if (Status st = read_finite(body, "toolface_deg", seg.toolface_deg, at, true); !st.ok()) {
      return st;
    }
    if (Status st = read_non_negative(body, "hold_s", seg.hold_s, at, false); !st.ok()) return st;
  }
  if (Status st = read_finite(body, "inclination_deg", seg.inclination_deg, at, true); !st.ok()) {
    return st;
  }
  if (seg.inclination_deg < 0.0 || seg.inclination_deg > 180.0) {
    return invalid(at + ".inclination_deg: must be in [0, 180]");
  }
  if (Status st = read_finite(body, "azimuth_deg", seg.azimuth_deg, at, true); !st.ok()) return st;
  if (Status st = read_non_negative(body, "ramp_s", seg.ramp_s, at, false); !st.ok()) return st;
  if (!(seg.duration_s() > 0.0)) {
    return invalid(at + ": the segment has no duration (set hold_s or ramp_s)");
  }
  return {};
}

Status parse_tool(const YAML::Node& node, ToolProgram& tool, const std::string& where) {
  if (!node.IsMap()) return invalid(where + ": expected a map" + line_of(node));
  if (Status st = runtime::reject_unknown_keys(node, {"id", "at_end", "program"}, where);
      !st.ok()) {
    return st;
  }
  if (!node["id"]) return invalid(where + ": missing required key 'id'");
  if (Status st = runtime::read_optional(node, "id", tool.tool_id, where); !st.ok()) return st;
  if (tool.tool_id.empty()) return invalid(where + ".id: must not be empty");
  if (Status st = runtime::check_tool_id(tool.tool_id); !st.ok()) {
    return invalid(where + ".id: " + st.message());
  }
  for (unsigned char c : tool.tool_id) {
    // Tool ids become DDS keys and CSV cells: printable, no separators.
    if (c <= ' ' || c == ',' || c == '"' || c == 0x7F) {
      return invalid(where + ".id: '" + tool.tool_id +
                     "' may not contain spaces, commas, quotes or control characters");
    }
  }
  std::string at_end = "loop";
  if (Status st = runtime::read_optional(node, "at_end", at_end, where); !st.ok()) return st;
  if (at_end == "loop") {
    tool.at_end = AtEnd::kLoop;
  } else if (at_end == "stop") {
    tool.at_end = AtEnd::kStop;
  } else if (at_end == "hold") {
    tool.at_end = AtEnd::kHold;
  } else {
    return invalid(where + ".at_end: '" + at_end + "' is not loop, stop or hold");
  }
  const YAML::Node program = node["program"];
  if (!program) return invalid(where + ": missing required key 'program'");
  if (!program.IsSequence() || program.size() == 0) {
    return invalid(where + ".program: expected a non-empty list of segments" + line_of(program));
  }
  for (std::size_t i = 0; i < program.size(); ++i) {
    AttitudeSegment seg;
    const std::string at = where + ".program[" + std::to_string(i) + "]";
    if (Status st = parse_segment(program[i], seg, at); !st.ok()) return st;
    if (i == 0 && seg.ramp_s > 0.0) {
      return invalid(at + ".ramp_s: the first segment has nothing to ramp from");
    }
    tool.segments.push_back(seg);
  }
  return {};
}

core::TrueAttitude start_of(const AttitudeSegment& seg) {
  return {seg.inclination_deg, core::wrap_360_deg(seg.azimuth_deg),
          core::wrap_360_deg(seg.toolface_deg)};
}

core::TrueAttitude end_of(const AttitudeSegment& seg) {
  core::TrueAttitude a = start_of(seg);
  if (seg.kind == AttitudeSegment::Kind::kSpin)
    a.toolface_deg = core::wrap_360_deg(seg.toolface_to_deg);
  return a;
}

double along_shorter_way(double from_deg, double to_deg, double f) {
  return core::wrap_360_deg(from_deg + f * core::angle_difference_deg(to_deg, from_deg));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t hash = 0xCBF29CE484222325ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001B3ull;
  }
  return hash;
}

}  // namespace

double AttitudeSegment::spin_s() const {
  if (kind != Kind::kSpin || !(rate_deg_s > 0.0)) return 0.0;
  return std::abs(toolface_to_deg - toolface_deg) / rate_deg_s;
}

double ToolProgram::duration_s() const {
  double total = 0.0;
  for (const auto& seg : segments) total += seg.duration_s();
  return total;
}

const ToolProgram* Scenario::find_tool(const std::string& tool_id) const {
  for (const auto& tool : tools) {
    if (tool.tool_id == tool_id) return &tool;
  }
  return nullptr;
}

core::Result<Scenario> parse_scenario(const YAML::Node& root, const std::string& origin) {
  Scenario s;
  s.origin = origin;
  const std::string& where = origin;
  if (!root || !root.IsMap()) return invalid(where + ": a scenario is a map of keys");
  if (Status st = runtime::reject_unknown_keys(
          root, {"rate_hz", "seed", "earth", "errors", "temperature_c", "tools"}, where);
      !st.ok()) {
    return st;
  }
  if (!root["rate_hz"]) return invalid(where + ": missing required key 'rate_hz'");
  if (Status st = read_finite(root, "rate_hz", s.rate_hz, where, true); !st.ok()) return st;
  if (s.rate_hz <= 0.0 || s.rate_hz > kMaxSimulatorRateHz) {
    return invalid(where + ".rate_hz: must be in (0, " + std::to_string(kMaxSimulatorRateHz) +
                   "] Hz (got " + std::to_string(s.rate_hz) + ")");
  }
  if (Status st = runtime::read_optional(root, "seed", s.seed, where); !st.ok()) return st;
  if (Status st = read_finite(root, "temperature_c", s.temperature_c, where, false); !st.ok()) {
    return st;
  }
  if (Status st = parse_earth(root["earth"], s, where + ".earth"); !st.ok()) return st;
  const YAML::Node errors = root["errors"];
  if (errors) {
    if (Status st = expect_map(errors, where + ".errors"); !st.ok()) return st;
    if (Status st = runtime::reject_unknown_keys(errors, {"inclinometer", "magnetometer"},
                                                 where + ".errors");
        !st.ok()) {
      return st;
    }
    if (Status st = parse_inclinometer_errors(errors["inclinometer"], s.errors,
                                              where + ".errors.inclinometer");
        !st.ok()) {
      return st;
    }
    if (Status st = parse_magnetometer_errors(errors["magnetometer"], s.errors,
                                              where + ".errors.magnetometer");
        !st.ok()) {
      return st;
    }
  }
  const YAML::Node tools = root["tools"];
  if (!tools) return invalid(where + ": missing required key 'tools'");
  if (!tools.IsSequence() || tools.size() == 0) {
    return invalid(where + ".tools: expected a non-empty list of tools" + line_of(tools));
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < tools.size(); ++i) {
    ToolProgram tool;
    if (Status st = parse_tool(tools[i], tool, where + ".tools[" + std::to_string(i) + "]");
        !st.ok()) {
      return st;
    }
    if (!ids.insert(tool.tool_id).second) {
      return invalid(where + ".tools[" + std::to_string(i) + "].id: duplicate tool id '" +
                     tool.tool_id + "'");
    }
    s.tools.push_back(std::move(tool));
  }
  return s;
}

core::Result<Scenario> load_scenario_text(const std::string& text, const std::string& origin) {
  auto root = runtime::parse_yaml_text(text, origin);
  if (!root.ok()) return root.status();
  return parse_scenario(root.value(), origin);
}

core::Result<Scenario> load_scenario_file(const std::string& path) {
  auto root = runtime::load_yaml_file(path);
  if (!root.ok()) {
    if (root.status().code() == StatusCode::kIoError) {
      return Status{StatusCode::kIoError, "cannot read scenario file " + path};
    }
    return root.status();
  }
  return parse_scenario(root.value(), path);
}

core::Result<Scenario> load_embedded_demo_scenario() {
  return load_scenario_text(std::string(embedded_demo_scenario()), "embedded demo scenario");
}

std::optional<core::TrueAttitude> attitude_at(const ToolProgram& program, double t_s) {
  if (program.segments.empty()) return std::nullopt;
  const double total = program.duration_s();
  double t = std::max(t_s, 0.0);
  if (t >= total) {
    switch (program.at_end) {
      case AtEnd::kStop:
        return std::nullopt;
      case AtEnd::kHold:
        return end_of(program.segments.back());
      case AtEnd::kLoop:
        t = std::fmod(t, total);
        break;
    }
  }
  core::TrueAttitude previous_end = start_of(program.segments.front());
  for (const auto& seg : program.segments) {
    if (t >= seg.duration_s()) {
      t -= seg.duration_s();
      previous_end = end_of(seg);
      continue;
    }
    const core::TrueAttitude start = start_of(seg);
    if (t < seg.ramp_s) {
      const double f = t / seg.ramp_s;
      return core::TrueAttitude{
          previous_end.inclination_deg + f * (start.inclination_deg - previous_end.inclination_deg),
          along_shorter_way(previous_end.azimuth_magnetic_deg, start.azimuth_magnetic_deg, f),
          along_shorter_way(previous_end.toolface_deg, start.toolface_deg, f)};
    }
    if (seg.kind == AttitudeSegment::Kind::kHold) return start;
    const double spun = std::min((t - seg.ramp_s) * seg.rate_deg_s,
                                 std::abs(seg.toolface_to_deg - seg.toolface_deg));
    const double direction = seg.toolface_to_deg > seg.toolface_deg ? 1.0 : -1.0;
    core::TrueAttitude a = start;
    a.toolface_deg = core::wrap_360_deg(seg.toolface_deg + direction * spun);
    return a;
  }
  // Rounding left t at the very end of the last segment.
  return end_of(program.segments.back());
}

double sample_time_s(const Scenario& scenario, std::uint64_t sequence) {
  return static_cast<double>(sequence) / scenario.rate_hz;
}

std::optional<core::TrueAttitude> true_attitude_at(const Scenario& scenario,
                                                   const std::string& tool_id,
                                                   std::uint64_t sequence) {
  const ToolProgram* tool = scenario.find_tool(tool_id);
  if (tool == nullptr) return std::nullopt;
  return attitude_at(*tool, sample_time_s(scenario, sequence));
}

core::SensorErrorModel errors_for_tool(const Scenario& scenario, const std::string& tool_id) {
  core::SensorErrorModel errors = scenario.errors;
  errors.seed = splitmix64(scenario.seed ^ fnv1a64(tool_id));
  return errors;
}

}  // namespace mwd::scenario
