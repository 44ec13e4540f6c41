#pragma once
// Where the magnetometer samples come from (a CSV file, or the bus filtered by tool) and where
// the operator's answers come from (stdin), behind small seams so the procedures run in tests
// without a bus or a terminal.
//
// read_sample_csv fails with kParseError when the header lacks hx, hy or hz; a bad row is
// rejected, counted and described, never used. BusSampleSource::subscribe fails with the
// bus's Status. Rejected bus samples (another tool, sensor status bits, non-finite counts, a
// gain other than the first sample's) are counted and logged.

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <istream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "mwd/core/status.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::calibrate {

struct Sample {
  Eigen::Vector3d mag_counts = Eigen::Vector3d::Zero();  // raw, sensor frame
  std::optional<double> counts_per_gauss;                // the gain, when the source knows it
  std::string step;                                      // turntable CSV: x_north, ...
  std::size_t line = 0;                                  // CSV: 1-based line of the row
};

// ---- CSV ----------------------------------------------------------------------------------

struct CsvSamples {
  std::vector<Sample> samples;
  bool has_step_column = false;
  std::size_t rows_rejected = 0;
  std::vector<std::string> rejections;  // the first kMaxRejectionMessages reasons, with lines
};
inline constexpr std::size_t kMaxRejectionMessages = 20;

// Header required: hx,hy,hz (raw counts), in any order; optional step (turntable); other
// columns (ax_deg, ay_deg, ...) are accepted and not used. A row is rejected when it is
// malformed, misses a field, holds a non-number or non-finite count, or the HMC5843 overflow
// code (-4096).
core::Result<CsvSamples> read_sample_csv(std::istream& in, const std::string& origin);
core::Result<CsvSamples> read_sample_csv_file(const std::string& path);

// ---- Sample sources -----------------------------------------------------------------------

struct NextSample {
  enum class Kind { kSample, kTimeout, kEnd };
  Kind kind = Kind::kTimeout;
  Sample sample;
};

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  // The next sample, waiting up to `timeout` for one; kEnd when a finite source is exhausted.
  virtual NextSample next(std::chrono::milliseconds timeout) = 0;
  // Forgets samples that arrived before now (a turntable step counts only what follows Enter).
  virtual void discard_pending() = 0;
  // True for a live stream (the bus), false for recorded rows.
  virtual bool live() const = 0;
  // Samples the source refused (bad status, non-finite, gain change), for the report.
  virtual std::size_t rejected_count() const { return 0; }
};

// Recorded samples, in order: a CSV replay standing in for the live stream.
class VectorSampleSource final : public SampleSource {
 public:
  explicit VectorSampleSource(std::vector<Sample> samples) : samples_(std::move(samples)) {}
  NextSample next(std::chrono::milliseconds timeout) override;
  void discard_pending() override {}  // recorded rows are already in procedure order
  bool live() const override { return false; }
  std::size_t remaining() const { return samples_.size() - position_; }

 private:
  std::vector<Sample> samples_;
  std::size_t position_ = 0;
};

struct BusSampleCounters {
  std::uint64_t accepted = 0;
  std::uint64_t other_tools = 0;
  std::uint64_t rejected_status = 0;      // overflow or another sensor status bit
  std::uint64_t rejected_non_finite = 0;  // non-finite counts or gain
  std::uint64_t rejected_gain = 0;        // a gain other than the first accepted sample's
  std::uint64_t dropped_queue_full = 0;
  std::vector<std::string> other_tool_ids;  // the first few seen
};

// Raw samples of one tool from the bus, queued for the procedure thread.
class BusSampleSource final : public SampleSource {
 public:
  static core::Result<std::unique_ptr<BusSampleSource>> subscribe(
      transport::MessageBus& bus, std::string tool_id, std::shared_ptr<spdlog::logger> logger);
  ~BusSampleSource() override;

  NextSample next(std::chrono::milliseconds timeout) override;
  void discard_pending() override;
  bool live() const override { return true; }
  std::size_t rejected_count() const override;
  BusSampleCounters counters() const;

  static constexpr std::size_t kMaxQueued = 100000;

 private:
  BusSampleSource(std::string tool_id, std::shared_ptr<spdlog::logger> logger);
  void on_sample(const transport::RawSampleMsg& message);

  const std::string tool_id_;
  std::shared_ptr<spdlog::logger> logger_;
  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Sample> queue_;
  std::optional<double> gain_;
  BusSampleCounters counters_;
  // Last member: destroyed first, so no handler runs while the members above go away.
  std::unique_ptr<transport::Subscription> subscription_;
};

// ---- Operator input -----------------------------------------------------------------------

class LineInput {
 public:
  enum class Status { kLine, kTimeout, kEnd };
  virtual ~LineInput() = default;
  // One line (without its line end), waiting up to `timeout`; kEnd at end of input.
  virtual Status read_line(std::string& line, std::chrono::milliseconds timeout) = 0;
};

// Lines from a file descriptor (stdin), with a timeout so a stop request is noticed while
// waiting for the operator. A last line without a line end still counts.
class FdLineInput final : public LineInput {
 public:
  explicit FdLineInput(int fd) : fd_(fd) {}
  Status read_line(std::string& line, std::chrono::milliseconds timeout) override;

 private:
  int fd_;
  std::string buffer_;
  bool end_ = false;
};

// Lines from a stream, answered at once (tests, scripted input).
class StreamLineInput final : public LineInput {
 public:
  explicit StreamLineInput(std::istream& in) : in_(in) {}
  Status read_line(std::string& line, std::chrono::milliseconds timeout) override;

 private:
  std::istream& in_;
};

}  // namespace mwd::calibrate
