#pragma once
// The gateway's YAML config file, apart from the `bus:` section (read by the service
// skeleton's BusOptions in main; deploy/config/gateway.yaml holds every key). Layout:
//   log_level: info
//   bus: {domain_id: 0, qos_file: ..., participant_profile: ...}
//   health_interval_ms: 1000
//   serial: {device: /dev/ttyS0, baud: 9600, data_bits: 8, parity: none, stop_bits: 1,
//            header: 0xFF, tool_id: tool-1, min_interval_ms: 0, reject_suspect: false,
//            write_timeout_ms: 250, max_age_ms: 2000}
//   log_store: {path: /var/lib/mwd/attitude.sqlite, batch_size: 256, flush_interval_ms: 200,
//               max_backlog: 1000000}   (attitudes held while the store fails; then shed)
//   wits: {enabled: false, device: "", baud: 9600, ... (serial keys), tcp_port: -1,
//          tcp_bind: 0.0.0.0, decimals: 2, live_interval_ms: 1000,
//          heartbeat_interval_ms: 30000, well_id: MWD,
//          items: {survey_measured_depth: 708, ..., heartbeat: 101}}   (0: item not sent)
//
// Failures (kInvalidArgument, naming file and key): an unknown key in any section, a value of
// the wrong type, an unsupported baud/parity/data or stop bits, a header that is not a byte or
// not a valid legacy header, a negative interval, a batch size of 0, a max_backlog below the
// batch size (check_gateway_config).

#include <chrono>
#include <string>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"
#include "mwd/gateway/gateway_service.hpp"
#include "mwd/gateway/wits_output.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/log_store/log_writer.hpp"

namespace mwd::gateway {

struct GatewayAppConfig {
  std::string log_level = "info";
  GatewayConfig gateway;
  log_store::LogStoreConfig log_store;
  log_store::LogWriterConfig log_writer;
  std::chrono::milliseconds health_interval{1000};
  WitsConfig wits;
};

// Reads the keys present (absent ones keep their values); `where` names the file in errors.
core::Status read_gateway_config(const YAML::Node& root, GatewayAppConfig& config,
                                 const std::string& where);

// What start-up needs that the file may leave out: a device, a (non-empty) tool id, a log
// store path.
// Call after flags have overridden the file.
core::Status check_gateway_config(const GatewayAppConfig& config);

}  // namespace mwd::gateway
