// mwd-solver: raw samples in, attitude and survey stations out, for every tool on the bus.
#include <chrono>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mwd/common/site_reference.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/solver/solver_config.hpp"
#include "mwd/solver/solver_service.hpp"

namespace {

constexpr const char* kDescription = R"(The solver service: subscribes raw samples and
magnetometer calibrations, publishes attitude and survey stations, and its counters on the
health topic. Flags override the config file.)";

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp app{"mwd-solver", kDescription};
  service::BusOptions bus_options{app};
  std::optional<std::string> model, hemisphere;
  std::optional<double> ref_field_nT, ref_dip_deg, declination_deg, convergence_deg;
  std::optional<std::string> ref_model;
  std::optional<double> ref_latitude_deg, ref_longitude_deg, ref_height_m;
  std::vector<std::string> tools;
  std::optional<int> health_interval_ms;
  std::optional<double> tool_idle_timeout_s;
  std::optional<std::string> journal;
  CLI::App& cli = app.cli();
  cli.add_option("--model", model, "exact | paper | paper-corrected | eq3");
  cli.add_option("--hemisphere", hemisphere, "upper | lower | from-dip");
  cli.add_option("--ref-field-nt", ref_field_nT, "reference total field, nT");
  cli.add_option("--ref-dip-deg", ref_dip_deg, "reference dip, deg");
  cli.add_option("--declination-deg", declination_deg, "east positive");
  cli.add_option("--convergence-deg", convergence_deg, "grid convergence");
  cli.add_option("--ref-model", ref_model,
                 "wmm2025 | wmm2020: field, dip and declination at each sample's date (a value "
                 "typed by --ref-field-nt, --ref-dip-deg, --declination-deg or the file overrides "
                 "the model's)");
  cli.add_option("--ref-latitude-deg", ref_latitude_deg, "the site's geodetic latitude");
  cli.add_option("--ref-longitude-deg", ref_longitude_deg, "the site's longitude, east positive");
  cli.add_option("--ref-height-m", ref_height_m, "the site's height above the WGS-84 ellipsoid");
  cli.add_option("--tool", tools,
                 "serve only these tools, the rig's allow-list (repeatable; default: every tool)");
  cli.add_option("--tool-idle-timeout-s", tool_idle_timeout_s,
                 "release a tool after this long without a raw sample (default 600)");
  cli.add_option("--journal", journal,
                 "the solution journal's file: the newest solutions kept across a kill and "
                 "given to a catching-up gateway after a restart (one per solver; docs/RIG.md)");
  cli.add_option("--health-interval-ms", health_interval_ms, "health topic period")
      ->check(CLI::PositiveNumber);
  if (auto code = app.parse(argc, argv)) return *code;

  // The file first, then the flags over it.
  solver::SolverServiceConfig config;
  std::string level = "info";
  const std::string& path = app.config_path();
  if (auto s = app.load_config([&](const YAML::Node& root) -> core::Status {
        if (auto st = runtime::read_optional(root, "log_level", level, path); !st.ok()) return st;
        return solver::read_solver_config(root, config, runtime::directory_of(path), path);
      });
      !s.ok()) {
    return app.fail(service::kExitUsage, s);
  }
  if (model) {
    auto parsed = core::parse_attitude_model(*model);
    if (!parsed.ok()) return app.fail(service::kExitUsage, "--model: " + parsed.status().message());
    config.solver.model = *parsed;
  }
  if (hemisphere) {
    auto parsed = core::parse_hemisphere(*hemisphere);
    if (!parsed.ok()) {
      return app.fail(service::kExitUsage, "--hemisphere: " + parsed.status().message());
    }
    config.solver.hemisphere = *parsed;
  }
  if (ref_field_nT) config.solver.reference.total_field_nT = ref_field_nT;
  if (ref_dip_deg) config.solver.reference.dip_deg = ref_dip_deg;
  if (declination_deg) {
    config.solver.reference.declination_deg = *declination_deg;
    config.declination_typed = true;
  }
  if (ref_model || ref_latitude_deg || ref_longitude_deg || ref_height_m) {
    common::ReferenceSite site = config.reference_site.value_or(common::ReferenceSite{});
    if (ref_model) site.model = *ref_model;
    if (ref_latitude_deg) site.latitude_deg = ref_latitude_deg;
    if (ref_longitude_deg) site.longitude_deg = ref_longitude_deg;
    if (ref_height_m) site.height_m = *ref_height_m;
    config.reference_site = site;
  }
  if (convergence_deg) config.solver.reference.grid_convergence_deg = *convergence_deg;
  if (health_interval_ms) config.health_interval = std::chrono::milliseconds(*health_interval_ms);
  if (tool_idle_timeout_s) {
    if (auto s = solver::set_idle_timeout(*tool_idle_timeout_s, config, "--tool-idle-timeout-s");
        !s.ok()) {
      return app.fail(service::kExitUsage, s);
    }
  }
  if (journal) config.journal_path = *journal;
  if (!tools.empty()) config.tools = std::set<std::string>(tools.begin(), tools.end());
  if (auto s = solver::validate_solver_config(config); !s.ok()) {
    return app.fail(service::kExitUsage, s);
  }
  // A model that is not valid today would flag every sample: refuse to start with it.
  if (config.reference_site) {
    auto site =
        common::SiteReference::create(solver::typed_reference(config), config.reference_site);
    const core::Status valid =
        site.ok() ? site->check_valid_at(runtime::wall_clock_ns()) : site.status();
    if (!valid.ok()) return app.fail(service::kExitUsage, valid);
  }

  auto logger = app.make_logger(level);
  if (!logger.ok()) return app.fail(service::kExitUsage, logger.status());

  if (bus_options.config().exclusive_ownership) {
    config.ownership_strength = bus_options.config().ownership_strength;
  }
  auto bus = transport::make_fastdds_bus(bus_options.config());
  if (!bus.ok()) {
    return app.fail(service::exit_code_for_open(bus.status()), "bus: " + bus.status().message());
  }
  {
    solver::SolverService service(**bus, config, *logger);
    if (auto s = service.start(); !s.ok()) return app.fail(service::kExitUnavailable, s);
    if (config.ownership_strength) {
      (*logger)->info("running on domain {}, exclusive ownership, strength {}",
                      bus_options.config().domain_id, *config.ownership_strength);
    } else {
      (*logger)->info("running on domain {}", bus_options.config().domain_id);
    }
    while (!app.shutdown().wait_for(std::chrono::milliseconds(500))) {
    }
    (*logger)->info("signal {}: stopping", app.shutdown().signal_number());
  }
  return service::kExitOk;
}
