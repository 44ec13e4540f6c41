#include "sample_sources.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <fstream>

#include "mwd/common/csv.hpp"
#include "mwd/core/sensor_reading.hpp"
#include "mwd/core/sensor_simulator.hpp"

namespace mwd::calibrate {
namespace {

constexpr std::size_t kMaxOtherToolIds = 8;

void reject(CsvSamples& out, std::size_t line, const std::string& why) {
  ++out.rows_rejected;
  if (out.rejections.size() < kMaxRejectionMessages) {
    out.rejections.push_back("line " + std::to_string(line) + ": " + why);
  }
}

}  // namespace

core::Result<CsvSamples> read_sample_csv(std::istream& in, const std::string& origin) {
  common::CsvReader reader(in);
  auto header = reader.next();
  if (!header) return core::Status{core::StatusCode::kParseError, origin + ": empty, no header"};
  if (!header->status.ok()) {
    return core::Status{core::StatusCode::kParseError,
                        origin + ": header: " + header->status.message()};
  }
  std::map<std::string, std::size_t> columns;
  for (std::size_t i = 0; i < header->fields.size(); ++i) {
    std::string name = header->fields[i];
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t\r") + 1);
    columns.emplace(name, i);
  }
  std::size_t index[3] = {0, 0, 0};
  const char* names[3] = {"hx", "hy", "hz"};
  for (int axis = 0; axis < 3; ++axis) {
    auto it = columns.find(names[axis]);
    if (it == columns.end()) {
      return core::Status{core::StatusCode::kParseError,
                          origin + ": the header has no column '" + names[axis] +
                              "' (needed: hx,hy,hz raw counts; optional: step)"};
    }
    index[axis] = it->second;
  }
  CsvSamples out;
  std::optional<std::size_t> step_index;
  if (auto it = columns.find("step"); it != columns.end()) {
    step_index = it->second;
    out.has_step_column = true;
  }
  const std::size_t needed = std::max({index[0], index[1], index[2], step_index.value_or(0)}) + 1;

  while (auto record = reader.next()) {
    if (!record->status.ok()) {
      reject(out, record->line_number, record->status.message());
      continue;
    }
    if (record->fields.size() < needed) {
      reject(out, record->line_number,
             std::to_string(record->fields.size()) + " fields, the header has " +
                 std::to_string(header->fields.size()));
      continue;
    }
    Sample sample;
    sample.line = record->line_number;
    bool good = true;
    for (int axis = 0; axis < 3 && good; ++axis) {
      auto value = common::parse_csv_number(record->fields[index[axis]]);
      if (!value.ok()) {
        reject(out, record->line_number,
               std::string(names[axis]) + ": " + value.status().message());
        good = false;
      } else if (!std::isfinite(*value)) {
        reject(out, record->line_number, std::string(names[axis]) + " is not finite");
        good = false;
      } else if (*value == core::kHmc5843OverflowCount) {
        reject(out, record->line_number,
               std::string(names[axis]) + " is the magnetometer's overflow code (-4096)");
        good = false;
      } else {
        sample.mag_counts(axis) = *value;
      }
    }
    if (!good) continue;
    if (step_index) {
      std::string step = record->fields[*step_index];
      step.erase(0, step.find_first_not_of(" \t"));
      step.erase(step.find_last_not_of(" \t\r") + 1);
      sample.step = std::move(step);
    }
    out.samples.push_back(std::move(sample));
  }
  return out;
}

core::Result<CsvSamples> read_sample_csv_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return core::Status{core::StatusCode::kIoError, path + ": cannot be opened"};
  auto result = read_sample_csv(in, path);
  if (in.bad()) return core::Status{core::StatusCode::kIoError, path + ": read error"};
  return result;
}

NextSample VectorSampleSource::next(std::chrono::milliseconds /*timeout*/) {
  if (position_ >= samples_.size()) return {NextSample::Kind::kEnd, {}};
  return {NextSample::Kind::kSample, samples_[position_++]};
}

// ---- BusSampleSource ----------------------------------------------------------------------

BusSampleSource::BusSampleSource(std::string tool_id, std::shared_ptr<spdlog::logger> logger)
    : tool_id_(std::move(tool_id)), logger_(std::move(logger)) {}

BusSampleSource::~BusSampleSource() {
  subscription_.reset();
}

core::Result<std::unique_ptr<BusSampleSource>> BusSampleSource::subscribe(
    transport::MessageBus& bus, std::string tool_id, std::shared_ptr<spdlog::logger> logger) {
  std::unique_ptr<BusSampleSource> source(
      new BusSampleSource(std::move(tool_id), std::move(logger)));
  BusSampleSource* self = source.get();
  auto subscription = bus.subscribe<transport::RawSampleMsg>(
      [self](const transport::RawSampleMsg& message, const transport::ReceiveInfo&) {
        self->on_sample(message);
      });
  if (!subscription.ok()) return subscription.status();
  source->subscription_ = std::move(subscription).value();
  return source;
}

void BusSampleSource::on_sample(const transport::RawSampleMsg& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (message.tool_id != tool_id_) {
    ++counters_.other_tools;
    auto& ids = counters_.other_tool_ids;
    if (ids.size() < kMaxOtherToolIds &&
        std::find(ids.begin(), ids.end(), message.tool_id) == ids.end()) {
      ids.push_back(message.tool_id);
    }
    return;
  }
  const Eigen::Vector3d counts(message.mag_counts[0], message.mag_counts[1], message.mag_counts[2]);
  const bool overflow = (message.magnetometer_status & core::kMagnetometerOverflow) != 0 ||
                        (counts.array() == core::kHmc5843OverflowCount).any();
  if (overflow || message.magnetometer_status != 0) {
    // Log the first and then every 100th, so a saturated tool does not flood the terminal.
    if (counters_.rejected_status++ % 100 == 0) {
      logger_->warn("sample {} of {} rejected: magnetometer status {:#x}{} ({} so far)",
                    message.sequence, tool_id_, message.magnetometer_status,
                    overflow ? " (overflow)" : "", counters_.rejected_status);
    }
    return;
  }
  if (!counts.allFinite() || !std::isfinite(message.mag_counts_per_gauss) ||
      !(message.mag_counts_per_gauss > 0.0)) {
    if (counters_.rejected_non_finite++ % 100 == 0) {
      logger_->warn("sample {} of {} rejected: non-finite counts or gain ({} so far)",
                    message.sequence, tool_id_, counters_.rejected_non_finite);
    }
    return;
  }
  if (!gain_) gain_ = message.mag_counts_per_gauss;
  if (message.mag_counts_per_gauss != *gain_) {
    // Samples at two gains are not one ellipsoid.
    if (counters_.rejected_gain++ % 100 == 0) {
      logger_->warn(
          "sample {} of {} rejected: gain {} counts/gauss, the run started at {} ({} so far)",
          message.sequence, tool_id_, message.mag_counts_per_gauss, *gain_,
          counters_.rejected_gain);
    }
    return;
  }
  if (queue_.size() >= kMaxQueued) {
    queue_.pop_front();
    if (counters_.dropped_queue_full++ % 1000 == 0) {
      logger_->warn("sample queue full: dropping the oldest ({} so far)",
                    counters_.dropped_queue_full);
    }
  }
  ++counters_.accepted;
  Sample sample;
  sample.mag_counts = counts;
  sample.counts_per_gauss = message.mag_counts_per_gauss;
  queue_.push_back(std::move(sample));
  arrived_.notify_one();
}

NextSample BusSampleSource::next(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!arrived_.wait_for(lock, timeout, [this] { return !queue_.empty(); })) {
    return {NextSample::Kind::kTimeout, {}};
  }
  NextSample out{NextSample::Kind::kSample, std::move(queue_.front())};
  queue_.pop_front();
  return out;
}

void BusSampleSource::discard_pending() {
  std::lock_guard<std::mutex> lock(mutex_);
  queue_.clear();
}

std::size_t BusSampleSource::rejected_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<std::size_t>(counters_.rejected_status + counters_.rejected_non_finite +
                                  counters_.rejected_gain + counters_.dropped_queue_full);
}

BusSampleCounters BusSampleSource::counters() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

// ---- Line input ---------------------------------------------------------------------------

LineInput::Status FdLineInput::read_line(std::string& line, std::chrono::milliseconds timeout) {
  auto take_line = [&]() -> bool {
    const auto newline = buffer_.find('\n');
    if (newline == std::string::npos) return false;
    line = buffer_.substr(0, newline);
    buffer_.erase(0, newline + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  };
  if (take_line()) return Status::kLine;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!end_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = poll(&pfd, 1, static_cast<int>(std::max<std::int64_t>(0, left.count())));
    if (ready < 0) {
      if (errno == EINTR) continue;
      end_ = true;
      break;
    }
    if (ready == 0) return Status::kTimeout;
    char chunk[4096];
    const ssize_t got = ::read(fd_, chunk, sizeof chunk);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      end_ = true;
      break;
    }
    if (got == 0) {
      end_ = true;
      break;
    }
    buffer_.append(chunk, static_cast<std::size_t>(got));
    if (take_line()) return Status::kLine;
  }
  if (!buffer_.empty()) {
    line = std::move(buffer_);
    buffer_.clear();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return Status::kLine;
  }
  return Status::kEnd;
}

LineInput::Status StreamLineInput::read_line(std::string& line,
                                             std::chrono::milliseconds /*timeout*/) {
  if (!std::getline(in_, line)) return Status::kEnd;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return Status::kLine;
}

}  // namespace mwd::calibrate
