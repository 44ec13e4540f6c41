#pragma once
// What one run of mwd-calibrate does: the method, where the samples come from, how many, the
// site's reference field, and where the calibration goes. Parsed from the `calibrate:` section
// of a YAML config and from flags (flags override), then validated as a whole.
//
// read_calibrate_config fails with kInvalidArgument naming the key on a wrong type or an
// unknown key; validate_calibrate_config fails with kInvalidArgument naming the option on a
// value out of its domain or options that contradict each other.

#include <cstddef>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"
#include "mwd/service/exit_codes.hpp"

namespace mwd::calibrate {

// Exit status of mwd-calibrate: the standard codes (mwd/service/exit_codes.hpp).
inline constexpr int kExitOk = service::kExitOk;
inline constexpr int kExitFailure = service::kExitFailure;  // the output file or publishing failed
inline constexpr int kExitUsage = service::kExitUsage;      // bad flags, config or input data
inline constexpr int kExitUnavailable = service::kExitUnavailable;  // the bus could not start
inline constexpr int kExitRefused = service::kExitIncomplete;  // too few or poorly spread samples
inline constexpr int kExitInterrupted = service::kExitInterrupted;  // SIGINT/SIGTERM or 'q' first

enum class Method { kEllipsoid, kTurntable };
core::Result<Method> parse_method(const std::string& name);
const char* method_name(Method method);

inline constexpr std::size_t kDefaultEllipsoidSamples = 300;

struct CalibrateConfig {
  std::string tool_id;  // required for the bus and for --publish
  Method method = Method::kEllipsoid;
  std::string csv_path;  // empty: samples from the bus
  // Ellipsoid: how many samples to collect (the bus: kDefaultEllipsoidSamples unless seconds
  // is set; a CSV: all rows unless set).
  std::optional<std::size_t> samples;
  std::optional<double> seconds;  // ellipsoid on the bus: collect for this long
  std::size_t per_step = 20;      // turntable: samples averaged per step
  std::optional<double> ref_field_nT;
  std::optional<double> ref_dip_deg;
  // Sensor gain for the scale when no reference field is given; empty: the samples' own
  // (bus messages carry it), 1300 counts/gauss (HMC5843 default) for a CSV.
  std::optional<double> counts_per_gauss;
  std::size_t min_samples = 30;
  double min_coverage_pct = 50.0;
  bool yes = false;  // turntable: do not wait for Enter at the prompts
  std::string output_path;
  bool publish = false;
  double publish_wait_s = 5.0;  // 0: until SIGINT/SIGTERM
  bool json = false;
};

// Reads the `calibrate:` map (keys: tool, method, samples, seconds, per_step, ref_field_nt,
// ref_dip_deg, counts_per_gauss, min_samples, min_coverage_pct, output, publish_wait_s).
// `where` names the file in errors.
core::Status read_calibrate_config(const YAML::Node& section, CalibrateConfig& config,
                                   const std::string& where);

core::Status validate_calibrate_config(const CalibrateConfig& config);

// Total field and dip to the horizontal field the turntable's axes see; nullopt without both.
std::optional<double> horizontal_field_nT(const CalibrateConfig& config);

}  // namespace mwd::calibrate
