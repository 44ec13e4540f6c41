#include "latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mwd::bench {
namespace {

// Nearest rank: the smallest value with at least p of the samples at or below it.
double rank_us(const std::vector<std::int64_t>& sorted, double p) {
  const double rank = std::ceil(p * static_cast<double>(sorted.size()));
  const std::size_t index =
      std::min(sorted.size() - 1, static_cast<std::size_t>(std::max(1.0, rank)) - 1);
  return static_cast<double>(sorted[index]) / 1000.0;
}

}  // namespace

LatencySummary summarize(std::vector<std::int64_t> latencies_ns) {
  LatencySummary summary;
  summary.count = latencies_ns.size();
  if (latencies_ns.empty()) return summary;
  std::sort(latencies_ns.begin(), latencies_ns.end());
  const long double total =
      std::accumulate(latencies_ns.begin(), latencies_ns.end(), static_cast<long double>(0));
  summary.min_us = static_cast<double>(latencies_ns.front()) / 1000.0;
  summary.mean_us = static_cast<double>(total / latencies_ns.size()) / 1000.0;
  summary.p50_us = rank_us(latencies_ns, 0.50);
  summary.p99_us = rank_us(latencies_ns, 0.99);
  summary.p999_us = rank_us(latencies_ns, 0.999);
  summary.max_us = static_cast<double>(latencies_ns.back()) / 1000.0;
  return summary;
}

SampleLedger::SampleLedger(std::vector<std::string> tool_ids, std::uint64_t first_sequence,
                           std::uint64_t capacity)
    : first_sequence_(first_sequence), capacity_(capacity) {
  tools_.resize(tool_ids.size());
  for (std::size_t i = 0; i < tool_ids.size(); ++i) {
    index_.emplace(tool_ids[i], i);
    tools_[i].publish_ns.assign(capacity, 0);
    tools_[i].latency_ns.assign(capacity, -1);
  }
}

void SampleLedger::published(std::size_t tool, std::uint64_t sequence, std::int64_t t_ns) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (tool >= tools_.size() || sequence < first_sequence_ ||
      sequence - first_sequence_ >= capacity_) {
    return;
  }
  tools_[tool].publish_ns[sequence - first_sequence_] = t_ns;
  if (published_ == 0) first_publish_ns_ = t_ns;
  last_publish_ns_ = std::max(last_publish_ns_, t_ns);
  ++published_;
}

void SampleLedger::received(const std::string& tool_id, std::uint64_t sequence,
                            std::int64_t t_sample_ns, std::int64_t t_receive_ns) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = index_.find(tool_id);
  if (it == index_.end()) {
    ++unexpected_;
    return;
  }
  if (sequence < first_sequence_) {
    ++warmup_;
    return;
  }
  const std::uint64_t slot = sequence - first_sequence_;
  if (slot >= capacity_) {
    ++unexpected_;
    return;
  }
  Tool& tool = tools_[it->second];
  const std::int64_t sent = tool.publish_ns[slot];
  if (sent == 0 || sent != t_sample_ns) {
    ++unexpected_;
    return;
  }
  if (tool.latency_ns[slot] >= 0) {
    ++duplicates_;
    return;
  }
  tool.latency_ns[slot] = t_receive_ns - sent;
  last_receive_ns_ = std::max(last_receive_ns_, t_receive_ns);
  ++received_;
}

void SampleLedger::withdraw(std::size_t tool, std::uint64_t sequence) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (tool >= tools_.size() || sequence < first_sequence_ ||
      sequence - first_sequence_ >= capacity_ ||
      tools_[tool].publish_ns[sequence - first_sequence_] == 0) {
    return;
  }
  tools_[tool].publish_ns[sequence - first_sequence_] = 0;
  --published_;
}

SampleLedger::Totals SampleLedger::totals() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Totals totals;
  totals.published = published_;
  totals.received = received_;
  totals.lost = published_ - received_;
  totals.duplicates = duplicates_;
  totals.unexpected = unexpected_;
  totals.warmup = warmup_;
  totals.first_publish_ns = first_publish_ns_;
  totals.last_publish_ns = last_publish_ns_;
  totals.last_receive_ns = last_receive_ns_;
  totals.latencies_ns.reserve(received_);
  for (const Tool& tool : tools_) {
    for (const std::int64_t latency : tool.latency_ns) {
      if (latency >= 0) totals.latencies_ns.push_back(latency);
    }
  }
  return totals;
}

std::vector<SampleLedger::Row> SampleLedger::rows() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<Row> rows;
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    for (std::uint64_t slot = 0; slot < capacity_; ++slot) {
      if (tools_[t].publish_ns[slot] == 0) continue;
      rows.push_back(
          {t, first_sequence_ + slot, tools_[t].publish_ns[slot], tools_[t].latency_ns[slot]});
    }
  }
  std::sort(rows.begin(), rows.end(),
            [](const Row& a, const Row& b) { return a.publish_ns < b.publish_ns; });
  return rows;
}

std::uint64_t SampleLedger::published_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return published_;
}

std::uint64_t SampleLedger::received_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

std::uint64_t SampleLedger::warmup_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return warmup_;
}

FrameTimeline::FrameTimeline(std::uint64_t modulus)
    : modulus_(modulus), first_sequence_(std::numeric_limits<std::uint64_t>::max()) {}

void FrameTimeline::start_window(std::uint64_t first_sequence) {
  const std::lock_guard<std::mutex> lock(mutex_);
  first_sequence_ = first_sequence;
}

void FrameTimeline::published(std::uint64_t sequence, std::int64_t t_ns) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (sequence >= publish_ns_.size()) {
    publish_ns_.resize(sequence + 1, 0);
    latency_ns_.resize(sequence + 1, -1);
  }
  publish_ns_[sequence] = t_ns;
}

void FrameTimeline::frame_read(std::uint64_t residue, std::int64_t t_read_ns) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
  // The latest published sequence with this residue.
  std::optional<std::uint64_t> match;
  for (std::uint64_t s = publish_ns_.size(); s-- > 0;) {
    if (s % modulus_ == residue % modulus_) {
      if (publish_ns_[s] != 0) match = s;
      break;
    }
  }
  if (!match) {
    ++unmatched_;
    return;
  }
  if (*match < first_sequence_) {
    ++warmup_;
    return;
  }
  if (latency_ns_[*match] >= 0) {
    ++repeated_;
    return;
  }
  latency_ns_[*match] = t_read_ns - publish_ns_[*match];
}

void FrameTimeline::frame_unmatched() {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++frames_;
  ++unmatched_;
}

FrameTimeline::Totals FrameTimeline::totals() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  Totals totals;
  for (std::uint64_t s = first_sequence_; s < publish_ns_.size(); ++s) {
    if (publish_ns_[s] == 0) continue;
    ++totals.published;
    if (latency_ns_[s] >= 0) totals.latencies_ns.push_back(latency_ns_[s]);
  }
  totals.framed = totals.latencies_ns.size();
  totals.missing = totals.published - totals.framed;
  totals.repeated = repeated_;
  totals.unmatched = unmatched_;
  totals.warmup = warmup_;
  return totals;
}

std::uint64_t FrameTimeline::frames_count() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return frames_;
}

}  // namespace mwd::bench
