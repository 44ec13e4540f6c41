#include "mwd/service/fastdds_log.hpp"

#include <chrono>
#include <mutex>
#include <string>
#include <utility>

#include <fastdds/dds/log/Log.hpp>

#include "mwd/runtime/peer_text.hpp"
#include "mwd/service/log_repeats.hpp"

namespace mwd::service {
namespace {

namespace fdds = eprosima::fastdds::dds;

// A run of one repeated entry within this window is one line and a count.
constexpr std::chrono::seconds kRepeatWindow{10};

class SpdlogConsumer final : public fdds::LogConsumer {
 public:
  explicit SpdlogConsumer(std::shared_ptr<spdlog::logger> logger) : logger_(std::move(logger)) {}

  // On Fast DDS's logging thread; spdlog's loggers are thread-safe.
  void Consume(const fdds::Log::Entry& entry) override {
    const std::string category = runtime::escape_for_log(
        entry.context.category != nullptr ? entry.context.category : std::string());
    Line line{level_of(entry.kind),
              "fastdds " + category + ": " + runtime::escape_for_log(entry.message)};
    const std::lock_guard<std::mutex> lock(mutex_);
    const LogRepeats::Outcome outcome =
        repeats_.on_line(std::to_string(line.level) + line.text, LogRepeats::Clock::now());
    report(outcome.earlier_repeats);
    if (!outcome.print) return;
    logger_->log(line.level, line.text);
    last_ = std::move(line);
  }

  // The count of a run still open (before the process ends).
  void report_repeats() {
    const std::lock_guard<std::mutex> lock(mutex_);
    report(repeats_.take_repeats());
  }

 private:
  struct Line {
    spdlog::level::level_enum level = spdlog::level::debug;
    std::string text;
  };

  static spdlog::level::level_enum level_of(fdds::Log::Kind kind) {
    switch (kind) {
      case fdds::Log::Kind::Error:
        return spdlog::level::err;
      case fdds::Log::Kind::Warning:
        return spdlog::level::warn;
      default:
        return spdlog::level::debug;
    }
  }

  void report(std::uint64_t repeats) {
    if (repeats == 0) return;
    logger_->log(last_.level, "{} ({} more times)", last_.text, repeats);
  }

  std::shared_ptr<spdlog::logger> logger_;
  std::mutex mutex_;
  LogRepeats repeats_{kRepeatWindow};
  Line last_;
};

// The consumer Fast DDS owns now (route_fastdds_log replaces it), for flush_fastdds_log.
std::mutex consumer_mutex;
SpdlogConsumer* current_consumer = nullptr;

}  // namespace

void route_fastdds_log(const std::shared_ptr<spdlog::logger>& logger) {
  auto consumer = std::make_unique<SpdlogConsumer>(logger);
  {
    const std::lock_guard<std::mutex> lock(consumer_mutex);
    current_consumer = consumer.get();
  }
  fdds::Log::ClearConsumers();
  fdds::Log::RegisterConsumer(std::move(consumer));
  const auto level = logger->level();
  fdds::Log::SetVerbosity(level <= spdlog::level::debug  ? fdds::Log::Kind::Info
                          : level <= spdlog::level::warn ? fdds::Log::Kind::Warning
                                                         : fdds::Log::Kind::Error);
}

void flush_fastdds_log() {
  fdds::Log::Flush();
  const std::lock_guard<std::mutex> lock(consumer_mutex);
  if (current_consumer != nullptr) current_consumer->report_repeats();
}

}  // namespace mwd::service
