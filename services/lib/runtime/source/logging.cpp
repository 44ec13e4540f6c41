#include "mwd/runtime/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace mwd::runtime {

core::Result<std::shared_ptr<spdlog::logger>> make_service_logger(const std::string& service,
                                                                  const std::string& level) {
  const spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  // from_str maps anything unknown to "off": only "off" itself may mean off.
  if (parsed == spdlog::level::off && level != "off") {
    return core::Status{
        core::StatusCode::kInvalidArgument,
        "unknown log level '" + level + "' (trace, debug, info, warn, error, critical, off)"};
  }
  auto logger = spdlog::get(service);
  if (!logger) logger = spdlog::stderr_color_mt(service);
  logger->set_level(parsed);
  logger->set_pattern("%Y-%m-%dT%H:%M:%S.%e %^%l%$ [%n] %v");
  logger->flush_on(spdlog::level::warn);
  return logger;
}

}  // namespace mwd::runtime
