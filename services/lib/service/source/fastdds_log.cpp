#include "mwd/service/fastdds_log.hpp"

#include <string>
#include <utility>

#include <fastdds/dds/log/Log.hpp>

#include "mwd/runtime/peer_text.hpp"

namespace mwd::service {
namespace {

namespace fdds = eprosima::fastdds::dds;

class SpdlogConsumer final : public fdds::LogConsumer {
 public:
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}

  // On Fast DDS's logging thread; spdlog's loggers are thread-safe.
  void Consume(const fdds::Log::Entry& entry) override {
    const std::string category = runtime::escape_for_log(
        entry.context.category != nullptr ? entry.context.category : std::string());
    const std::string message = runtime::escape_for_log(entry.message);
    switch (entry.kind) {
      case fdds::Log::Kind::Error:
        logger_->error("fastdds {}: {}", category, message);
        break;
      case fdds::Log::Kind::Warning:
        logger_->warn("fastdds {}: {}", category, message);
        break;
      default:
        logger_->debug("fastdds {}: {}", category, message);
        break;
    }
  }

 private:
  std::shared_ptr<spdlog::logger> logger_;
};

}  // namespace

void route_fastdds_log(const std::shared_ptr<spdlog::logger>& logger) {
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>(logger));
  const auto level = logger->level();
  fdds::Log::SetVerbosity(level <= spdlog::level::debug  ? fdds::Log::Kind::Info
                          : level <= spdlog::level::warn ? fdds::Log::Kind::Warning
                                                         : fdds::Log::Kind::Error);
}

void flush_fastdds_log() {
  fdds::Log::Flush();
}

}  // namespace mwd::service
