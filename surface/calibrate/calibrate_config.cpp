#include "calibrate_config.hpp"

#include <cmath>
#include <cstdint>

#include "mwd/core/angles.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::calibrate {
namespace {

core::Status invalid(std::string message) {
  return {core::StatusCode::kInvalidArgument, std::move(message)};
}

bool positive_finite(double value) {
  return std::isfinite(value) && value > 0.0;
}

// A count from YAML: read as a signed number so that a negative one is an error, not a wrap.
core::Status read_count(const YAML::Node& section, const std::string& key,
                        std::optional<std::size_t>& value, const std::string& where) {
  if (section[key]) {
    std::int64_t v = 0;
    if (auto s = runtime::read_optional(section, key, v, where); !s.ok()) return s;
    if (v < 1) return invalid(where + "." + key + ": must be at least 1, got " + std::to_string(v));
    value = static_cast<std::size_t>(v);
  }
  return {};
}

}  // namespace

core::Result<Method> parse_method(const std::string& name) {
  if (name == "ellipsoid") return Method::kEllipsoid;
  if (name == "turntable") return Method::kTurntable;
  return invalid("unknown method '" + name + "' (ellipsoid, turntable)");
}

const char* method_name(Method method) {
  return method == Method::kTurntable ? "turntable" : "ellipsoid";
}

core::Status read_calibrate_config(const YAML::Node& section, CalibrateConfig& config,
                                   const std::string& where) {
  if (!section.IsMap()) return invalid(where + ": must be a map");
  if (auto s = runtime::reject_unknown_keys(
          section,
          {"tool", "method", "samples", "seconds", "per_step", "ref_field_nt", "ref_dip_deg",
           "counts_per_gauss", "min_samples", "min_coverage_pct", "output", "publish_wait_s"},
          where);
      !s.ok()) {
    return s;
  }
  std::string method = method_name(config.method);
  for (const core::Status& s :
       {runtime::read_optional(section, "tool", config.tool_id, where),
        runtime::read_optional(section, "method", method, where),
        runtime::read_optional(section, "output", config.output_path, where),
        runtime::read_optional(section, "min_coverage_pct", config.min_coverage_pct, where),
        runtime::read_optional(section, "publish_wait_s", config.publish_wait_s, where)}) {
    if (!s.ok()) return s;
  }
  auto parsed = parse_method(method);
  if (!parsed.ok()) return invalid(where + ".method: " + parsed.status().message());
  config.method = *parsed;

  std::optional<std::size_t> per_step, min_samples;
  for (const core::Status& s : {read_count(section, "samples", config.samples, where),
                                read_count(section, "per_step", per_step, where),
                                read_count(section, "min_samples", min_samples, where)}) {
    if (!s.ok()) return s;
  }
  if (per_step) config.per_step = *per_step;
  if (min_samples) config.min_samples = *min_samples;

  for (const auto& [key, target] :
       {std::pair<const char*, std::optional<double>*>{"seconds", &config.seconds},
        {"ref_field_nt", &config.ref_field_nT},
        {"ref_dip_deg", &config.ref_dip_deg},
        {"counts_per_gauss", &config.counts_per_gauss}}) {
    if (!section[key]) continue;
    double v = 0.0;
    if (auto s = runtime::read_optional(section, key, v, where); !s.ok()) return s;
    *target = v;
  }
  return {};
}

core::Status validate_calibrate_config(const CalibrateConfig& config) {
  const bool from_bus = config.csv_path.empty();
  if (from_bus && config.tool_id.empty()) {
    return invalid("--tool is required when the samples come from the bus (or give --csv)");
  }
  if (config.publish && config.tool_id.empty()) {
    return invalid("--publish needs --tool: the calibration is published for one tool");
  }
  if (config.samples && *config.samples == 0) return invalid("--samples must be at least 1");
  if (config.per_step == 0) return invalid("--per-step must be at least 1");
  if (config.seconds) {
    if (!positive_finite(*config.seconds)) return invalid("--seconds must be a positive number");
    if (config.method != Method::kEllipsoid) {
      return invalid("--seconds applies to --method ellipsoid only");
    }
    if (!from_bus) return invalid("--seconds applies to samples from the bus, not to --csv");
  }
  if (config.ref_field_nT && !positive_finite(*config.ref_field_nT)) {
    return invalid("--ref-field-nt must be a positive number of nT");
  }
  if (config.ref_dip_deg &&
      !(std::isfinite(*config.ref_dip_deg) && std::abs(*config.ref_dip_deg) < 90.0)) {
    return invalid("--ref-dip-deg must be between -90 and 90 (exclusive)");
  }
  if (config.method == Method::kTurntable &&
      config.ref_field_nT.has_value() != config.ref_dip_deg.has_value()) {
    return invalid(
        "--method turntable needs both --ref-field-nt and --ref-dip-deg (the axes see the "
        "horizontal field, total * cos(dip)), or neither (axes normalised with the sensor gain)");
  }
  if (config.counts_per_gauss && !positive_finite(*config.counts_per_gauss)) {
    return invalid("--counts-per-gauss must be a positive number");
  }
  if (!(std::isfinite(config.min_coverage_pct) && config.min_coverage_pct >= 0.0 &&
        config.min_coverage_pct <= 100.0)) {
    return invalid("--min-coverage-pct must be between 0 and 100");
  }
  if (!(std::isfinite(config.publish_wait_s) && config.publish_wait_s >= 0.0)) {
    return invalid("--publish-wait-s must be 0 (until interrupted) or a positive number");
  }
  return {};
}

std::optional<double> horizontal_field_nT(const CalibrateConfig& config) {
  if (!config.ref_field_nT || !config.ref_dip_deg) return std::nullopt;
  return *config.ref_field_nT * std::cos(core::deg_to_rad(*config.ref_dip_deg));
}

}  // namespace mwd::calibrate
