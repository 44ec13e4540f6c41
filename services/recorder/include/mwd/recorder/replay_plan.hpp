#pragma once
// What a replay does with a file, decided before anything is published: which channels are
// replayed (a rig topic with its own type, CDR messages, an omgidl schema), which are left out
// by the topic filter, and which are refused and why; and the pacing that turns log times into
// send deadlines. Pure: no DDS, no clock reads, no I/O.
//
// Nothing here fails; a refused channel carries its reason.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"

namespace mwd::recorder {

struct ChannelDecision {
  std::uint16_t channel_id = 0;
  std::string topic;
  std::string type_name;
  enum class Kind { kReplay, kFilteredOut, kRefused } kind = Kind::kRefused;
  std::string reason;  // for kRefused: why, in words a person can act on
};

// One decision per channel of the file, in the file's channel order. An empty filter replays
// every channel that can be replayed.
std::vector<ChannelDecision> plan_channels(const mcap::FileInfo& info,
                                           const std::set<std::string>& topic_filter);

// Filter entries that match no channel of the file (a typo must not pass in silence).
std::vector<std::string> unmatched_topics(const mcap::FileInfo& info,
                                          const std::set<std::string>& topic_filter);

// The log-time window [start, end) of a replay: start_offset from the file's first message,
// duration from there (0: to the end).
struct ReplayWindow {
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = UINT64_MAX;
};
ReplayWindow replay_window(const mcap::FileInfo& info, double start_offset_s, double duration_s);

// Send deadlines from absolute time: t_send = t0 + (log_time - log_time0) / rate, anchored at
// the first message, so an early or late send never shifts the ones after it (no drift over
// long files). rate 0: as fast as possible (every deadline is "now").
class Pacer {
 public:
  explicit Pacer(double rate) : rate_(rate) {}
  // The deadline of a message (on the clock `now_ns` is read from). The first call anchors.
  std::int64_t deadline_ns(std::uint64_t log_time_ns, std::int64_t now_ns);
  // Forget the anchor (a loop's next pass starts afresh).
  void reset() { anchor_.reset(); }
  double rate() const { return rate_; }

 private:
  struct Anchor {
    std::uint64_t log_time_ns;
    std::int64_t wall_ns;
  };
  double rate_;
  std::optional<Anchor> anchor_;
};

// Send-time error (actual - scheduled) summary.
class TimingStats {
 public:
  void add(std::int64_t error_ns) { errors_.push_back(error_ns); }
  std::size_t count() const { return errors_.size(); }
  // The q-quantile (0..1, nearest rank) of the errors; 0 when empty.
  std::int64_t quantile_ns(double q) const;
  std::int64_t max_ns() const;

 private:
  std::vector<std::int64_t> errors_;
};

}  // namespace mwd::recorder
