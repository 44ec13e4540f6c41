#include "mwd/service/service_app.hpp"

#include <utility>

#include "mwd/runtime/logging.hpp"
#include "mwd/runtime/yaml_config.hpp"

namespace mwd::service {

ServiceApp::ServiceApp(std::string name, const std::string& description,
                       std::vector<ExitCodeNote> notes)
    : cli_(std::move(name), description, std::move(notes)) {
  cli()
      .add_option("--config", config_path_, "YAML config file (flags override it)")
      ->check(CLI::ExistingFile)
      ->type_name("FILE");
  cli().add_option("--log-level", log_level_flag_,
                   "trace, debug, info, warn, error, critical, off");
}

std::optional<int> ServiceApp::parse(int argc, const char* const* argv) {
  return cli_.parse(argc, argv);
}

std::string ServiceApp::config_where() const {
  return config_path_.empty() ? std::string("config") : config_path_;
}

void ServiceApp::add_config_section(
    std::function<core::Status(const YAML::Node&, const std::string&)> from_file,
    std::function<void()> apply_flags) {
  sections_.push_back({std::move(from_file), std::move(apply_flags)});
}

core::Status ServiceApp::load_config(
    const std::function<core::Status(const YAML::Node&)>& read_service) {
  if (!config_path_.empty()) {
    auto root = runtime::load_yaml_file(config_path_);
    if (!root.ok()) return root.status();
    if (core::Status st = read_service(root.value()); !st.ok()) return st;
    for (const Section& section : sections_) {
      if (core::Status st = section.from_file(root.value(), config_path_); !st.ok()) return st;
    }
  }
  for (const Section& section : sections_) section.apply_flags();
  return {};
}

core::Result<std::shared_ptr<spdlog::logger>> ServiceApp::make_logger(
    const std::string& configured_level) {
  auto made = runtime::make_service_logger(name(), log_level_flag_.value_or(configured_level));
  if (!made.ok()) {
    return core::Status{made.status().code(),
                        (log_level_flag_ ? "--log-level: " : config_where() + ".log_level: ") +
                            made.status().message()};
  }
  logger_ = made.value();
  for (const auto& callback : logger_callbacks_) callback(logger_);
  return logger_;
}

void ServiceApp::on_logger(std::function<void(const std::shared_ptr<spdlog::logger>&)> callback) {
  logger_callbacks_.push_back(std::move(callback));
}

int ServiceApp::fail(int code, const std::string& message) const {
  // Before make_logger (a bad flag value, a bad config): a logger at the default level, so
  // that this line too has the one log format.
  std::shared_ptr<spdlog::logger> logger = logger_;
  if (!logger) {
    auto made = runtime::make_service_logger(name(), "info");
    if (!made.ok()) return cli_.fail(code, message);
    logger = made.value();
  }
  logger->error("{}", message);
  logger->flush();
  return code;
}

}  // namespace mwd::service
