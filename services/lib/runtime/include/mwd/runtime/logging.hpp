#pragma once
// One named spdlog logger per service, to stderr, with a level from config or flags.

#include <memory>
#include <string>

#include <spdlog/spdlog.h>

#include "mwd/core/status.hpp"

namespace mwd::runtime {

// level: trace, debug, info, warn, error, critical, off. Fails on an unknown level.
core::Result<std::shared_ptr<spdlog::logger>> make_service_logger(const std::string& service,
                                                                  const std::string& level);

}  // namespace mwd::runtime
