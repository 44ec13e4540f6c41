// mwd-rig-depth: the rig's depth on the bus (topic mwd/rig_depth, durable). Simulated from a
// scenario tool's program (drilling while the attitude moves, still while it holds), or entered
// by hand: --set M holds one depth, --manual reads depths typed on stdin, one per line.
#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include "mwd/depth/drilling_profile.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/peer_text.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/scenario/scenario.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"

namespace {

// A depth typed by hand: a finite number of metres >= 0, nothing else on the line.
std::optional<double> parse_depth(const std::string& line) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(line, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (line.find_first_not_of(" \t\r", used) != std::string::npos) return std::nullopt;
  if (!std::isfinite(value) || value < 0.0) return std::nullopt;
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  using service::kExitUsage;
  service::ServiceApp service_app{
      "mwd-rig-depth", "The rig's depth on the bus: simulated from a scenario, or entered by hand"};
  service::BusOptions bus_options{service_app};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](int code, const std::string& message) {
    return service_app.fail(code, message);
  };
  std::string scenario_path, tool, well_id = "well-1", log_level = "info";
  depth::DrillingProfile profile;
  double rate_hz = 1.0;
  std::optional<double> set_depth;
  bool manual = false;
  std::uint64_t count = 0;
  app.add_option("--scenario", scenario_path,
                 "simulate from this scenario (default: the embedded demo scenario)");
  app.add_option("--tool", tool,
                 "the scenario tool whose program drives the depth (default: first)");
  app.add_option("--well-id", well_id, "the well the depth belongs to (default well-1)");
  app.add_option("--start-depth-m", profile.start_depth_m, "simulated bit depth at the start");
  app.add_option("--rop-m-per-h", profile.rop_m_per_h, "simulated rate of penetration");
  app.add_option("--rate-hz", rate_hz, "simulated readings per second")->check(CLI::PositiveNumber);
  app.add_option("--count", count, "simulate N readings, then exit (0: until stopped)");
  auto* set_option = app.add_option("--set", set_depth, "hold this bit depth (m), entered by hand");
  app.add_flag("--manual", manual, "read bit depths (m) from stdin, one per line")
      ->excludes(set_option);
  if (auto code = service_app.parse(argc, argv)) return *code;

  const std::string& config_path = service_app.config_path();
  const auto read_depth = [&](const YAML::Node& r) -> core::Status {
    if (!r || r.IsNull()) return {};
    for (core::Status st :
         {runtime::reject_unknown_keys(r, {"log_level", "bus", "depth"}, config_path),
          runtime::read_optional(r, "log_level", log_level, config_path)}) {
      if (!st.ok()) return st;
    }
    const YAML::Node d = r["depth"];
    if (!d) return {};
    const std::string where = config_path + ".depth";
    for (core::Status st :
         {runtime::reject_unknown_keys(
              d, {"well_id", "scenario", "tool", "start_depth_m", "rop_m_per_h", "rate_hz"}, where),
          runtime::read_optional(d, "well_id", well_id, where),
          runtime::read_optional(d, "scenario", scenario_path, where),
          runtime::read_optional(d, "tool", tool, where),
          runtime::read_optional(d, "start_depth_m", profile.start_depth_m, where),
          runtime::read_optional(d, "rop_m_per_h", profile.rop_m_per_h, where),
          runtime::read_optional(d, "rate_hz", rate_hz, where)}) {
      if (!st.ok()) return st;
    }
    return {};
  };
  if (auto st = service_app.load_config(read_depth); !st.ok())
    return fail(kExitUsage, st.message());
  if (well_id.empty()) return fail(kExitUsage, "the well id must not be empty");
  if (auto st = depth::check_profile(profile); !st.ok()) return fail(kExitUsage, st.message());
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    return fail(kExitUsage, "rate_hz must be positive");
  if (set_depth && (!std::isfinite(*set_depth) || *set_depth < 0.0)) {
    return fail(kExitUsage, "--set: a depth is a finite number of metres >= 0");
  }

  auto logger = service_app.make_logger(log_level);
  if (!logger.ok()) return fail(kExitUsage, logger.status().message());
  auto log = logger.value();

  // The simulated tool, before DDS starts: a bad scenario stops here.
  std::optional<scenario::Scenario> scenario;
  const scenario::ToolProgram* program = nullptr;
  if (!set_depth && !manual) {
    auto loaded = scenario_path.empty() ? scenario::load_embedded_demo_scenario()
                                        : scenario::load_scenario_file(scenario_path);
    if (!loaded.ok()) return fail(kExitUsage, loaded.status().message());
    scenario = std::move(loaded).value();
    program = tool.empty() ? &scenario->tools.front() : scenario->find_tool(tool);
    if (program == nullptr)
      return fail(kExitUsage, "no tool '" + tool + "' in " + scenario->origin);
  }

  auto bus = transport::make_fastdds_bus(bus_options.config());
  if (!bus.ok()) return fail(service::exit_code_for_open(bus.status()), bus.status().message());
  auto writer = bus.value()->writer<transport::RigDepthMsg>();
  if (!writer.ok()) return fail(service::kExitUnavailable, writer.status().message());

  const auto publish = [&](double bit_depth_m, const char* source) {
    transport::RigDepthMsg msg;
    msg.well_id = well_id;
    msg.t_ns = runtime::wall_clock_ns();
    msg.bit_depth_m = bit_depth_m;
    msg.hole_depth_m = bit_depth_m;  // on bottom: the bit is at the hole's depth
    msg.source = source;
    if (auto st = writer.value()->write(msg); !st.ok()) {
      log->warn("depth {:.2f} m not published: {}", bit_depth_m, st.message());
      return false;
    }
    return true;
  };

  if (set_depth) {
    // Held for late joiners (the topic is durable) until stopped.
    publish(*set_depth, "manual");
    log->info("holding bit depth {:.2f} m for well {}", *set_depth, well_id);
    while (!service_app.shutdown().wait_for(std::chrono::milliseconds(500))) {
    }
  } else if (manual) {
    log->info("well {}: type the bit depth in metres, one per line", well_id);
    std::string line;
    std::uint64_t line_number = 0;
    while (!service_app.shutdown().wait_for(std::chrono::milliseconds(0))) {
      pollfd in{STDIN_FILENO, POLLIN, 0};
      if (poll(&in, 1, 200) <= 0) continue;
      if (!std::getline(std::cin, line)) break;  // end of input: keep nothing running
      ++line_number;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const auto depth = parse_depth(line);
      if (!depth) {
        log->warn("line {}: '{}' is not a depth in metres (>= 0); ignored", line_number,
                  runtime::escape_for_log(line));
        continue;
      }
      if (publish(*depth, "manual")) log->info("bit depth {:.2f} m", *depth);
    }
  } else {
    const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
    const auto start = std::chrono::steady_clock::now();
    log->info("simulating well {} from tool {} of {}: {:.1f} m, {:.1f} m/h while drilling", well_id,
              program->tool_id, scenario->origin, profile.start_depth_m, profile.rop_m_per_h);
    for (std::uint64_t n = 0; count == 0 || n < count; ++n) {
      const auto due = start + n * period;
      bool stopped = false;
      while (std::chrono::steady_clock::now() < due) {
        if (service_app.shutdown().wait_for(std::chrono::milliseconds(10))) {
          stopped = true;
          break;
        }
      }
      if (stopped) break;
      const double t_s = std::chrono::duration<double>(due - start).count();
      publish(depth::bit_depth_at(*program, t_s, profile), "simulator");
    }
  }
  if (!writer.value()->wait_for_acknowledgments(std::chrono::seconds(5))) {
    log->warn("the last depth was not acknowledged by every reader within 5 s");
  }
  return service::kExitOk;
}
