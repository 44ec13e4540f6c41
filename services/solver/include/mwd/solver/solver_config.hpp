#pragma once
// The solver's YAML config (everything but `log_level` and `bus`, which every service shares):
//
//   solver:      {model, hemisphere, toolface_switch_deg, toolface_hysteresis_deg, tools,
//                 health_interval_ms, instance_name, tool_idle_timeout_s, journal,
//                 journal_solutions}
//                (tools: the allow-list, exact ids; tool_idle_timeout_s: 0.001 to 86400,
//                default 600; journal: the solution journal's file, relative to the config
//                file, default none; journal_solutions: its slots, 16 to 4194304, default 65536)
//   reference:   {total_field_nT, dip_deg, declination_deg, grid_convergence_deg,
//                 model, latitude_deg, longitude_deg, height_m}
//                (with a model, total field, dip and declination come from it at each sample's
//                date unless typed: a typed value overrides the model's)
//   qc:          {total_field_tolerance_nT, dip_tolerance_deg, inclinometer_excess_tolerance,
//                 gravity_tolerance_g}
//   mounting:    {inclinometer: "+x,+y,+z", magnetometer: "+x,+y,+z"}
//   calibrations: {<tool id>: <calibration file>, ...}   (relative to the config file)
//   survey:      {enabled, window_samples, max_gravity_spread_g, max_field_spread_nT}
//
// Fails (kInvalidArgument / kParseError / kIoError) naming the key and file: an unknown key, a
// wrong type, a value out of its domain, a calibration file that cannot be read.

#include <string>

#include <yaml-cpp/yaml.h>

#include "mwd/solver/solver_service.hpp"

namespace mwd::solver {

// `base_dir` resolves relative calibration paths; `where` names the file in messages.
core::Status read_solver_config(const YAML::Node& root, SolverServiceConfig& config,
                                const std::string& base_dir, const std::string& where);

// The typed-in part of the reference (what overrides a model's values).
common::TypedReference typed_reference(const SolverServiceConfig& config);

// Sets config.tool_idle_timeout from seconds (0.001 to 86400; else kInvalidArgument naming
// `what`): the key's and the flag's one check.
core::Status set_idle_timeout(double seconds, SolverServiceConfig& config, const std::string& what);

// Checks what no single key can: ranges and combinations. Also for values set by flags.
core::Status validate_solver_config(const SolverServiceConfig& config);

}  // namespace mwd::solver
