#include "mwd/solver/solver_config.hpp"

#include <cmath>
#include <vector>

#include "mwd/common/calibration_file.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::solver {
namespace {

using core::Status;
using core::StatusCode;
using runtime::read_optional;

Status invalid(const std::string& message) {
  return {StatusCode::kInvalidArgument, message};
}

// Reads an optional<double> key (absent keeps it unset).
Status read_optional_number(const YAML::Node& node, const std::string& key,
                            std::optional<double>& value, const std::string& where) {
  if (!node[key]) return {};
  double number = 0.0;
  if (Status s = read_optional(node, key, number, where); !s.ok()) return s;
  value = number;
  return {};
}

}  // namespace

Status set_idle_timeout(double seconds, SolverServiceConfig& config, const std::string& what) {
  // A millisecond at least (a test's), a day at most: beyond that a rig's past tools pile up.
  if (!(std::isfinite(seconds) && seconds >= 0.001 && seconds <= 86400.0)) {
    return invalid(what + ": " + std::to_string(seconds) +
                   " is not a time in seconds from 0.001 to 86400");
  }
  config.tool_idle_timeout =
      std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(seconds * 1000.0)));
  return {};
}

namespace {

Status read_solver_section(const YAML::Node& node, SolverServiceConfig& config,
                           const std::string& base_dir, const std::string& where) {
  if (Status s = runtime::reject_unknown_keys(
          node,
          {"model", "hemisphere", "toolface_switch_deg", "toolface_hysteresis_deg", "tools",
           "health_interval_ms", "instance_name", "tool_idle_timeout_s", "journal",
           "journal_solutions"},
          where);
      !s.ok()) {
    return s;
  }
  std::string model(core::to_string(config.solver.model));
  std::string hemisphere(core::to_string(config.solver.hemisphere));
  std::vector<std::string> tools(config.tools.begin(), config.tools.end());
  long long health_ms = config.health_interval.count();
  double idle_s = std::chrono::duration<double>(config.tool_idle_timeout).count();
  long long journal_solutions = static_cast<long long>(config.journal_solutions);
  for (Status s :
       {read_optional(node, "model", model, where),
        read_optional(node, "hemisphere", hemisphere, where),
        read_optional(node, "toolface_switch_deg", config.solver.toolface_switch_deg, where),
        read_optional(node, "toolface_hysteresis_deg", config.toolface_hysteresis_deg, where),
        read_optional(node, "tools", tools, where),
        read_optional(node, "health_interval_ms", health_ms, where),
        read_optional(node, "instance_name", config.instance_name, where),
        read_optional(node, "tool_idle_timeout_s", idle_s, where),
        read_optional(node, "journal", config.journal_path, where),
        read_optional(node, "journal_solutions", journal_solutions, where)}) {
    if (!s.ok()) return s;
  }
  // Relative to the config file, like every path in it.
  if (!config.journal_path.empty() && config.journal_path.front() != '/' && !base_dir.empty()) {
    config.journal_path = base_dir + "/" + config.journal_path;
  }
  if (journal_solutions < static_cast<long long>(SolutionJournal::kMinCapacity) ||
      journal_solutions > static_cast<long long>(SolutionJournal::kMaxCapacity)) {
    return invalid(where + ".journal_solutions: " + std::to_string(journal_solutions) +
                   " is not from " + std::to_string(SolutionJournal::kMinCapacity) + " to " +
                   std::to_string(SolutionJournal::kMaxCapacity));
  }
  config.journal_solutions = static_cast<std::size_t>(journal_solutions);
  auto parsed_model = core::parse_attitude_model(model);
  if (!parsed_model.ok()) return invalid(where + ".model: " + parsed_model.status().message());
  auto parsed_hemisphere = core::parse_hemisphere(hemisphere);
  if (!parsed_hemisphere.ok()) {
    return invalid(where + ".hemisphere: " + parsed_hemisphere.status().message());
  }
  config.solver.model = *parsed_model;
  config.solver.hemisphere = *parsed_hemisphere;
  config.tools = std::set<std::string>(tools.begin(), tools.end());
  config.health_interval = std::chrono::milliseconds(health_ms);
  if (Status s = set_idle_timeout(idle_s, config, where + ".tool_idle_timeout_s"); !s.ok())
    return s;
  return {};
}

Status read_reference_section(const YAML::Node& node, SolverServiceConfig& config,
                              const std::string& where) {
  if (Status s = runtime::reject_unknown_keys(
          node,
          {"total_field_nT", "dip_deg", "declination_deg", "grid_convergence_deg", "model",
           "latitude_deg", "longitude_deg", "height_m"},
          where);
      !s.ok()) {
    return s;
  }
  core::ReferenceField& reference = config.solver.reference;
  for (Status s :
       {read_optional_number(node, "total_field_nT", reference.total_field_nT, where),
        read_optional_number(node, "dip_deg", reference.dip_deg, where),
        read_optional(node, "declination_deg", reference.declination_deg, where),
        read_optional(node, "grid_convergence_deg", reference.grid_convergence_deg, where)}) {
    if (!s.ok()) return s;
  }
  if (node["declination_deg"]) config.declination_typed = true;
  // Any of the site's keys makes a model reference; validation says what is missing.
  if (node["model"] || node["latitude_deg"] || node["longitude_deg"] || node["height_m"]) {
    common::ReferenceSite site = config.reference_site.value_or(common::ReferenceSite{});
    for (Status s : {read_optional(node, "model", site.model, where),
                     read_optional_number(node, "latitude_deg", site.latitude_deg, where),
                     read_optional_number(node, "longitude_deg", site.longitude_deg, where),
                     read_optional(node, "height_m", site.height_m, where)}) {
      if (!s.ok()) return s;
    }
    config.reference_site = site;
  }
  return {};
}

Status read_qc_section(const YAML::Node& node, core::QcLimits& limits, const std::string& where) {
  if (Status s =
          runtime::reject_unknown_keys(node,
                                       {"total_field_tolerance_nT", "dip_tolerance_deg",
                                        "inclinometer_excess_tolerance", "gravity_tolerance_g"},
                                       where);
      !s.ok()) {
    return s;
  }
  for (Status s :
       {read_optional(node, "total_field_tolerance_nT", limits.total_field_tolerance_nT, where),
        read_optional(node, "dip_tolerance_deg", limits.dip_tolerance_deg, where),
        read_optional(node, "inclinometer_excess_tolerance", limits.inclinometer_excess_tolerance,
                      where),
        read_optional(node, "gravity_tolerance_g", limits.gravity_tolerance_g, where)}) {
    if (!s.ok()) return s;
  }
  return {};
}

Status read_mounting_section(const YAML::Node& node, SensorMounting& mounting,
                             const std::string& where) {
  if (Status s = runtime::reject_unknown_keys(node, {"inclinometer", "magnetometer"}, where);
      !s.ok()) {
    return s;
  }
  for (const auto& [key, target] :
       {std::pair<const char*, core::AxisMounting*>{"inclinometer", &mounting.inclinometer},
        std::pair<const char*, core::AxisMounting*>{"magnetometer", &mounting.magnetometer}}) {
    std::string text = target->to_string();
    if (Status s = read_optional(node, key, text, where); !s.ok()) return s;
    auto parsed = core::AxisMounting::parse(text);
    if (!parsed.ok()) return invalid(where + "." + key + ": " + parsed.status().message());
    *target = *parsed;
  }
  return {};
}

Status read_calibrations_section(const YAML::Node& node, SolverServiceConfig& config,
                                 const std::string& base_dir, const std::string& where) {
  if (!node.IsMap()) return invalid(where + ": expected a map of tool id to calibration file");
  for (const auto& entry : node) {
    const std::string tool = entry.first.as<std::string>();
    std::string path;
    try {
      path = entry.second.as<std::string>();
    } catch (const YAML::Exception&) {
      return invalid(where + "." + tool + ": expected the path of a calibration file");
    }
    if (!path.empty() && path.front() != '/' && !base_dir.empty()) path = base_dir + "/" + path;
    auto calibration = common::load_calibration_file(path);
    if (!calibration.ok()) {
      return {calibration.status().code(),
              where + "." + tool + ": " + calibration.status().message()};
    }
    config.calibrations[tool] = *calibration;
  }
  return {};
}

Status read_survey_section(const YAML::Node& node, SolverServiceConfig& config,
                           const std::string& where) {
  if (Status s = runtime::reject_unknown_keys(node,
                                              {"enabled", "window_samples", "max_gravity_spread_g",
                                               "max_field_spread_nT", "well_id", "sensor_offset_m"},
                                              where);
      !s.ok()) {
    return s;
  }
  for (Status s :
       {read_optional(node, "enabled", config.survey_enabled, where),
        read_optional(node, "window_samples", config.stillness.window_samples, where),
        read_optional(node, "max_gravity_spread_g", config.stillness.max_gravity_spread_g, where),
        read_optional(node, "max_field_spread_nT", config.stillness.max_field_spread_nT, where),
        read_optional(node, "well_id", config.well_id, where),
        read_optional(node, "sensor_offset_m", config.sensor_offset_m, where)}) {
    if (!s.ok()) return s;
  }
  return {};
}

}  // namespace

Status read_solver_config(const YAML::Node& root, SolverServiceConfig& config,
                          const std::string& base_dir, const std::string& where) {
  if (Status s = runtime::reject_unknown_keys(
          root,
          {"log_level", "bus", "solver", "reference", "qc", "mounting", "calibrations", "survey"},
          where);
      !s.ok()) {
    return s;
  }
  if (root["solver"]) {
    if (Status s = read_solver_section(root["solver"], config, base_dir, where + ": solver");
        !s.ok()) {
      return s;
    }
  }
  if (root["reference"]) {
    if (Status s = read_reference_section(root["reference"], config, where + ": reference");
        !s.ok()) {
      return s;
    }
  }
  if (root["qc"]) {
    if (Status s = read_qc_section(root["qc"], config.solver.limits, where + ": qc"); !s.ok()) {
      return s;
    }
  }
  if (root["mounting"]) {
    if (Status s = read_mounting_section(root["mounting"], config.mounting, where + ": mounting");
        !s.ok()) {
      return s;
    }
  }
  if (root["calibrations"]) {
    if (Status s = read_calibrations_section(root["calibrations"], config, base_dir,
                                             where + ": calibrations");
        !s.ok()) {
      return s;
    }
  }
  if (root["survey"]) {
    if (Status s = read_survey_section(root["survey"], config, where + ": survey"); !s.ok()) {
      return s;
    }
  }
  return validate_solver_config(config);
}

common::TypedReference typed_reference(const SolverServiceConfig& config) {
  return {config.solver.reference, config.declination_typed};
}

Status validate_solver_config(const SolverServiceConfig& config) {
  const auto& solver = config.solver;
  for (const std::string& tool : config.tools) {
    if (Status s = runtime::check_tool_id(tool); !s.ok())
      return invalid("solver.tools: " + s.message());
  }
  for (const auto& [tool, calibration] : config.calibrations) {
    if (Status s = runtime::check_tool_id(tool); !s.ok())
      return invalid("calibrations: " + s.message());
  }
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(std::isfinite(solver.toolface_switch_deg) && solver.toolface_switch_deg >= 0.0 &&
        solver.toolface_switch_deg < 90.0)) {
    return invalid("toolface_switch_deg must be in [0, 90)");
  }
  if (!(std::isfinite(config.toolface_hysteresis_deg) && config.toolface_hysteresis_deg >= 0.0)) {
    return invalid("toolface_hysteresis_deg must be finite and not negative");
  }
  if (solver.reference.total_field_nT && !positive(*solver.reference.total_field_nT)) {
    return invalid("reference.total_field_nT must be positive");
  }
  if (solver.reference.dip_deg &&
      !(std::isfinite(*solver.reference.dip_deg) && std::abs(*solver.reference.dip_deg) <= 90.0)) {
    return invalid("reference.dip_deg must be in [-90, 90]");
  }
  if (!std::isfinite(solver.reference.declination_deg) ||
      !std::isfinite(solver.reference.grid_convergence_deg)) {
    return invalid("reference.declination_deg and grid_convergence_deg must be finite");
  }
  if (solver.hemisphere == core::Hemisphere::kFromDip && !solver.reference.dip_deg &&
      !config.reference_site) {
    return invalid("solver.hemisphere from-dip needs reference.dip_deg or reference.model");
  }
  if (auto site = common::SiteReference::create(typed_reference(config), config.reference_site);
      !site.ok()) {
    return site.status();
  }
  if (!positive(solver.limits.total_field_tolerance_nT) ||
      !positive(solver.limits.dip_tolerance_deg) ||
      !positive(solver.limits.inclinometer_excess_tolerance) ||
      !positive(solver.limits.gravity_tolerance_g)) {
    return invalid("qc tolerances must be positive");
  }
  if (!config.mounting.inclinometer.maps_z_to_z()) {
    return invalid("mounting.inclinometer must keep z as the tool axis");
  }
  if (config.stillness.window_samples < 2) return invalid("survey.window_samples must be >= 2");
  if (!positive(config.stillness.max_gravity_spread_g) ||
      !positive(config.stillness.max_field_spread_nT)) {
    return invalid("survey spreads must be positive");
  }
  if (!std::isfinite(config.sensor_offset_m) || config.sensor_offset_m < 0.0) {
    return invalid("survey.sensor_offset_m must be a distance >= 0 (the sensor behind the bit)");
  }
  if (config.well_id.empty()) {
    return invalid("survey.well_id must not be empty");
  }
  if (config.health_interval.count() <= 0) return invalid("solver.health_interval_ms must be > 0");
  for (const std::string& tool : config.tools) {
    if (tool.empty()) return invalid("solver.tools holds an empty tool id");
  }
  return {};
}

}  // namespace mwd::solver
