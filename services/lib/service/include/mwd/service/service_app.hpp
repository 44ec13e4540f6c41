#pragma once
// The skeleton of every mwd service and bus tool: blocks SIGINT/SIGTERM before any thread
// starts (runtime::ShutdownSignal), the standard flags --config FILE, --log-level, --version,
// the config file read first and the flags laid over it, one logger in the one log format, and
// the exit status of exit_codes.hpp. Sections that more than one service has (the `bus:`
// section, see bus_options.hpp) plug in with add_config_section.
//
// A main() reads:
//   ServiceApp app{"mwd-x", kDescription};          // first: before any thread starts
//   BusOptions bus{app};                            // when it uses the DDS bus
//   app.cli().add_option(...);                      // its own flags
//   if (auto code = app.parse(argc, argv)) return *code;
//   if (auto st = app.load_config(read_my_keys); !st.ok()) return app.fail(kExitUsage, st);
//   ... flags over the config ...
//   auto log = app.make_logger(config.log_level);
//   ... run until app.shutdown() says stop ...

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/logger.h>
#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"
#include "mwd/runtime/shutdown.hpp"
#include "mwd/service/cli_app.hpp"
#include "mwd/service/exit_codes.hpp"

namespace mwd::service {

class ServiceApp {
 public:
  ServiceApp(std::string name, const std::string& description,
             std::vector<ExitCodeNote> notes = {});
  ServiceApp(const ServiceApp&) = delete;
  ServiceApp& operator=(const ServiceApp&) = delete;

  CLI::App& cli() { return cli_.cli(); }
  const CLI::App& cli() const { return cli_.cli(); }
  const std::string& name() const { return cli_.name(); }
  runtime::ShutdownSignal& shutdown() { return shutdown_; }

  // As CliApp::parse.
  std::optional<int> parse(int argc, const char* const* argv);

  // The --config path ("" when none) and the name errors use for it ("config" when none).
  const std::string& config_path() const { return config_path_; }
  std::string config_where() const;

  // Reads the --config file (nothing when none was given): its root goes to read_service (the
  // executable's own keys; it must accept the keys of the added sections), then to each added
  // section; then each section lays its flags over what the file said. Fails with the file's,
  // read_service's or a section's Status.
  core::Status load_config(const std::function<core::Status(const YAML::Node&)>& read_service);

  // A section shared by several executables: from_file reads it from the config root (called
  // only when a file was given), apply_flags lays its flags over it (always called).
  void add_config_section(
      std::function<core::Status(const YAML::Node&, const std::string&)> from_file,
      std::function<void()> apply_flags);

  // The logger of this executable at the --log-level flag when given, else configured_level;
  // the one log format of every service. Fails on an unknown level. Each on_logger callback
  // then gets the logger (the bus takes it, and routes Fast DDS's own log to it).
  core::Result<std::shared_ptr<spdlog::logger>> make_logger(const std::string& configured_level);
  void on_logger(std::function<void(const std::shared_ptr<spdlog::logger>&)> callback);
  // The logger made by make_logger, or null before.
  const std::shared_ptr<spdlog::logger>& logger() const { return logger_; }

  // Logs the error in the one log format (before make_logger: at the default level) and
  // returns code.
  int fail(int code, const std::string& message) const;
  int fail(int code, const core::Status& status) const { return fail(code, status.message()); }

 private:
  struct Section {
    std::function<core::Status(const YAML::Node&, const std::string&)> from_file;
    std::function<void()> apply_flags;
  };

  runtime::ShutdownSignal shutdown_;  // first: the signals are blocked before anything else
  CliApp cli_;
  std::string config_path_;
  std::optional<std::string> log_level_flag_;
  std::vector<Section> sections_;
  std::vector<std::function<void(const std::shared_ptr<spdlog::logger>&)>> logger_callbacks_;
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace mwd::service
