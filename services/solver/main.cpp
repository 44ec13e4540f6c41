// mwd-solver: raw samples in, attitude and survey stations out, for every tool on the bus.
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "mwd/runtime/logging.hpp"
#include "mwd/runtime/shutdown.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/solver/solver_config.hpp"
#include "mwd/solver/solver_service.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace {

constexpr const char* kDescription = R"(The solver service: subscribes raw samples and
magnetometer calibrations, publishes attitude and survey stations, and its counters on the
health topic. Flags override the config file.)";

int fail(const std::string& message) {
  std::cerr << "mwd-solver: " << message << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  runtime::ShutdownSignal shutdown;

  CLI::App app{kDescription, "mwd-solver"};
  app.set_version_flag("--version", std::string("mwd-solver ") + MWD_VERSION);
  std::string config_path;
  std::optional<std::string> log_level, model, hemisphere;
  std::optional<double> ref_field_nT, ref_dip_deg, declination_deg, convergence_deg;
  std::vector<std::string> tools;
  std::optional<int> health_interval_ms;
  transport::FastDdsBusConfig bus_flags;
  app.add_option("--config", config_path, "YAML config file")->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off");
  app.add_option("--model", model, "exact | paper | paper-corrected | eq3");
  app.add_option("--hemisphere", hemisphere, "upper | lower | from-dip");
  app.add_option("--ref-field-nt", ref_field_nT, "reference total field, nT");
  app.add_option("--ref-dip-deg", ref_dip_deg, "reference dip, deg");
  app.add_option("--declination-deg", declination_deg, "east positive");
  app.add_option("--convergence-deg", convergence_deg, "grid convergence");
  app.add_option("--tool", tools, "serve only these tools (repeatable; default: every tool)");
  app.add_option("--health-interval-ms", health_interval_ms, "health topic period")
      ->check(CLI::PositiveNumber);
  transport::add_bus_options(app, bus_flags);
  CLI11_PARSE(app, argc, argv);

  // The file first, then the flags over it.
  solver::SolverServiceConfig config;
  transport::FastDdsBusConfig bus_config;
  bus_config.participant_name = "mwd-solver";
  std::string level = "info";
  if (!config_path.empty()) {
    auto root = runtime::load_yaml_file(config_path);
    if (!root.ok()) return fail(root.status().message());
    if (auto s = runtime::read_optional(*root, "log_level", level, config_path); !s.ok()) {
      return fail(s.message());
    }
    if ((*root)["bus"]) {
      if (auto s = transport::read_bus_config((*root)["bus"], bus_config, config_path + ": bus");
          !s.ok()) {
        return fail(s.message());
      }
    }
    if (auto s = solver::read_solver_config(*root, config, runtime::directory_of(config_path),
                                            config_path);
        !s.ok()) {
      return fail(s.message());
    }
  }
  if (log_level) level = *log_level;
  if (app.count("--domain-id") > 0) bus_config.domain_id = bus_flags.domain_id;
  if (app.count("--qos-file") > 0) bus_config.qos_file = bus_flags.qos_file;
  if (model) {
    auto parsed = core::parse_attitude_model(*model);
    if (!parsed.ok()) return fail("--model: " + parsed.status().message());
    config.solver.model = *parsed;
  }
  if (hemisphere) {
    auto parsed = core::parse_hemisphere(*hemisphere);
    if (!parsed.ok()) return fail("--hemisphere: " + parsed.status().message());
    config.solver.hemisphere = *parsed;
  }
  if (ref_field_nT) config.solver.reference.total_field_nT = ref_field_nT;
  if (ref_dip_deg) config.solver.reference.dip_deg = ref_dip_deg;
  if (declination_deg) config.solver.reference.declination_deg = *declination_deg;
  if (convergence_deg) config.solver.reference.grid_convergence_deg = *convergence_deg;
  if (health_interval_ms) config.health_interval = std::chrono::milliseconds(*health_interval_ms);
  if (!tools.empty()) config.tools = std::set<std::string>(tools.begin(), tools.end());
  if (auto s = solver::validate_solver_config(config); !s.ok()) return fail(s.message());

  auto logger = runtime::make_service_logger("mwd-solver", level);
  if (!logger.ok()) return fail(logger.status().message());

  auto bus = transport::make_fastdds_bus(bus_config);
  if (!bus.ok()) return fail("bus: " + bus.status().message());
  {
    solver::SolverService service(**bus, config, *logger);
    if (auto s = service.start(); !s.ok()) return fail(s.message());
    (*logger)->info("running on domain {}", bus_config.domain_id);
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    (*logger)->info("signal {}: stopping", shutdown.signal_number());
  }
  return 0;
}
