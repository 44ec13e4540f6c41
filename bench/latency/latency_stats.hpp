#pragma once
// Bookkeeping of one measured run: which samples were published when, which came back (and
// how late), and the percentiles of the latencies. Thread-safe: the publisher, the bus's
// receive thread and the serial reader use it at once.
//
// Nothing here fails; samples that do not belong to the run are counted, not trusted.

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace mwd::bench {

// Nearest-rank percentiles over latencies in ns, reported in µs. All zero when count is 0.
struct LatencySummary {
  std::size_t count = 0;
  double min_us = 0.0;
  double mean_us = 0.0;
  double p50_us = 0.0;
  double p99_us = 0.0;
  double p999_us = 0.0;
  double max_us = 0.0;
};
LatencySummary summarize(std::vector<std::int64_t> latencies_ns);

// Samples of a run: tools 0..tool_ids.size()-1, sequences first_sequence ..
// first_sequence + capacity - 1 (the measured window). Sequences below first_sequence are the
// warm-up (only tool 0 sends them): counted apart.
class SampleLedger {
 public:
  SampleLedger(std::vector<std::string> tool_ids, std::uint64_t first_sequence,
               std::uint64_t capacity);

  // Publish time (wall clock, ns) of a sample in the window, recorded before the write so the
  // answer cannot overtake it; withdrawn when the write failed.
  void published(std::size_t tool, std::uint64_t sequence, std::int64_t t_ns);
  void withdraw(std::size_t tool, std::uint64_t sequence);
  // An attitude arrived at t_receive_ns carrying the sample's id and time.
  void received(const std::string& tool_id, std::uint64_t sequence, std::int64_t t_sample_ns,
                std::int64_t t_receive_ns);

  struct Totals {
    std::uint64_t published = 0;
    std::uint64_t received = 0;    // distinct published samples that came back
    std::uint64_t lost = 0;        // published - received
    std::uint64_t duplicates = 0;  // a sample that came back again
    std::uint64_t unexpected = 0;  // unknown tool, sequence never published, wrong sample time
    std::uint64_t warmup = 0;      // attitudes of warm-up samples
    std::int64_t first_publish_ns = 0;
    std::int64_t last_publish_ns = 0;
    std::int64_t last_receive_ns = 0;
    std::vector<std::int64_t> latencies_ns;
  };
  Totals totals() const;
  // Every published sample: tool index, sequence, publish time, latency (-1: not received).
  struct Row {
    std::size_t tool;
    std::uint64_t sequence;
    std::int64_t publish_ns;
    std::int64_t latency_ns;
  };
  std::vector<Row> rows() const;

  std::uint64_t published_count() const;
  std::uint64_t received_count() const;
  std::uint64_t warmup_count() const;

 private:
  struct Tool {
    std::vector<std::int64_t> publish_ns;  // 0: not published
    std::vector<std::int64_t> latency_ns;  // -1: not received
  };

  const std::uint64_t first_sequence_;
  const std::uint64_t capacity_;
  std::unordered_map<std::string, std::size_t> index_;
  mutable std::mutex mutex_;
  std::vector<Tool> tools_;
  std::uint64_t published_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t duplicates_ = 0;
  std::uint64_t unexpected_ = 0;
  std::uint64_t warmup_ = 0;
  std::int64_t first_publish_ns_ = 0;
  std::int64_t last_publish_ns_ = 0;
  std::int64_t last_receive_ns_ = 0;
};

// Tool 0's publish times by sequence (warm-up included), and the frames matched to them.
class FrameTimeline {
 public:
  // Every frame counts as warm-up until start_window() names the first measured sequence.
  explicit FrameTimeline(std::uint64_t modulus);
  void start_window(std::uint64_t first_sequence);

  void published(std::uint64_t sequence, std::int64_t t_ns);
  // A frame read at t_read_ns carrying this sequence residue: matched to the latest published
  // sample with that residue. Frames of warm-up samples are counted apart.
  void frame_read(std::uint64_t residue, std::int64_t t_read_ns);
  void frame_unmatched();  // a frame that is not tool 0's

  struct Totals {
    std::uint64_t published = 0;  // in the window
    std::uint64_t framed = 0;     // distinct window samples that reached the line
    std::uint64_t missing = 0;    // published - framed
    std::uint64_t repeated = 0;   // a sample framed again
    std::uint64_t unmatched = 0;  // frames naming no published sample, or not tool 0's
    std::uint64_t warmup = 0;
    std::vector<std::int64_t> latencies_ns;
  };
  Totals totals() const;
  std::uint64_t frames_count() const;  // window frames and warm-up frames

 private:
  const std::uint64_t modulus_;
  mutable std::mutex mutex_;
  std::uint64_t first_sequence_;
  std::vector<std::int64_t> publish_ns_;  // by sequence from 0
  std::vector<std::int64_t> latency_ns_;  // by sequence from 0; -1: not framed
  std::uint64_t repeated_ = 0;
  std::uint64_t unmatched_ = 0;
  std::uint64_t warmup_ = 0;
  std::uint64_t frames_ = 0;
};

}  // namespace mwd::bench
