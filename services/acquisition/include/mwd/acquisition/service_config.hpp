#pragma once
// The service's YAML config, apart from its `bus:` section (service::read_bus_config reads
// that). Keys and defaults in services/acquisition/README.md and deploy/config/acquisition.yaml
// (test_example_configs holds that file to these defaults).
//
// Failures: kInvalidArgument naming `where.key` for an unknown key, a wrong type or a value
// out of range (source not simulator|hardware, rate not positive, hardware rate above 50 Hz,
// SPI speed above 1 MHz, output not dds|can, a bad `can:` section, I2C address outside 0x03..0x77,
// gain outside 0..7, empty tool id).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/acquisition/hardware_source.hpp"
#include "mwd/can/can_link_config.hpp"
#include "mwd/core/status.hpp"

namespace mwd::acquisition {

enum class SourceKind { kSimulator, kHardware };
// Where samples go: the rig's DDS bus, or the downhole CAN bus (docs/CAN.md).
enum class OutputKind { kDds, kCan };

struct ServiceConfig {
  std::string log_level = "info";
  SourceKind source = SourceKind::kSimulator;
  std::string scenario;            // path; empty: the embedded demo scenario
  std::optional<double> rate_hz;   // overrides the scenario's rate, or hardware.rate_hz
  std::vector<std::string> tools;  // simulator: which of the scenario's tools; empty: all
  std::uint64_t max_samples = 0;   // per tool; 0: run until stopped
  double health_interval_s = 5.0;
  double wait_for_readers_s = 0.0;  // see AcquisitionConfig
  int min_readers = 1;              // see AcquisitionConfig
  HardwareConfig hardware;
  OutputKind output = OutputKind::kDds;
  can::CanLinkConfig can;  // the `can:` section, for output: can
};

// The top-level keys this service knows (besides its own, `bus` for the transport).
core::Status read_service_config(const YAML::Node& root, ServiceConfig& config,
                                 const std::string& where);

// Checks that the combination is usable (a hardware rate within the HMC5843's 50 Hz, ...).
core::Status validate_service_config(const ServiceConfig& config, const std::string& where);

SourceKind parse_source_kind(const std::string& text, bool& ok);
OutputKind parse_output_kind(const std::string& text, bool& ok);

}  // namespace mwd::acquisition
