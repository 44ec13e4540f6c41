#include "mwd/service/cli_app.hpp"

#include <iostream>
#include <utility>

namespace mwd::service {

CliApp::CliApp(std::string name, const std::string& description, std::vector<ExitCodeNote> notes)
    : name_(std::move(name)), app_(description, name_) {
  app_.set_version_flag("--version", name_ + " " + MWD_VERSION);
  app_.footer(exit_codes_help(notes));
}

std::optional<int> CliApp::parse(int argc, const char* const* argv) {
  try {
    app_.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end with 0; every other parse error is a usage error.
    return app_.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

int CliApp::fail(int code, const std::string& message) const {
  std::cerr << name_ << ": error: " << message << '\n';
  return code;
}

}  // namespace mwd::service
