#pragma once
// The command line every mwd executable shares: CLI11 with --version, the exit status list in
// --help, and parse errors mapped to exit status 2. Needs no logging or config library, so the
// file tools (mwd-solve, mwd-mcap, ...) use it alone; ServiceApp builds on it.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "mwd/service/exit_codes.hpp"

namespace mwd::service {

class CliApp {
 public:
  // name: the executable's name (also in --version); notes: its own meaning of exit codes.
  CliApp(std::string name, const std::string& description, std::vector<ExitCodeNote> notes = {});
  CliApp(const CliApp&) = delete;
  CliApp& operator=(const CliApp&) = delete;

  CLI::App& cli() { return app_; }
  const CLI::App& cli() const { return app_; }
  const std::string& name() const { return name_; }

  // Parses the command line. Returns the exit status when the process should end now: 0 after
  // --help or --version, kExitUsage (with CLI11's message on stderr) for a bad flag.
  std::optional<int> parse(int argc, const char* const* argv);

  // Writes "<name>: error: <message>" to stderr and returns code.
  int fail(int code, const std::string& message) const;

 private:
  std::string name_;
  CLI::App app_;
};

}  // namespace mwd::service
