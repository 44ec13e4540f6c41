#include "mwd/recorder/replay_plan.hpp"

#include <algorithm>
#include <cmath>

#include "mwd/transport/fastdds_topics.hpp"

namespace mwd::recorder {
namespace {

const mcap::Schema* find_schema(const mcap::FileInfo& info, std::uint16_t id) {
  for (const mcap::Schema& schema : info.schemas) {
    if (schema.id == id) return &schema;
  }
  return nullptr;
}

}  // namespace

std::vector<ChannelDecision> plan_channels(const mcap::FileInfo& info,
                                           const std::set<std::string>& topic_filter) {
  std::vector<ChannelDecision> decisions;
  for (const mcap::Channel& channel : info.channels) {
    ChannelDecision d;
    d.channel_id = channel.id;
    d.topic = channel.topic;
    const mcap::Schema* schema = find_schema(info, channel.schema_id);
    if (schema != nullptr) d.type_name = schema->name;
    if (!topic_filter.empty() && topic_filter.count(channel.topic) == 0) {
      d.kind = ChannelDecision::Kind::kFilteredOut;
      decisions.push_back(std::move(d));
      continue;
    }
    const transport::FastDdsTopic* rig = transport::find_fastdds_topic(channel.topic);
    d.kind = ChannelDecision::Kind::kRefused;
    if (channel.message_encoding != "cdr") {
      d.reason = "message encoding '" + channel.message_encoding + "' is not cdr";
    } else if (schema == nullptr) {
      d.reason = "unknown schema: the channel has none (schema id " +
                 std::to_string(channel.schema_id) + ")";
    } else if (schema->encoding != "omgidl") {
      d.reason = "unknown schema: encoding '" + schema->encoding + "' is not omgidl";
    } else if (rig == nullptr) {
      // The instance key of a type the rig does not know cannot be computed; publishing it
      // keyless would merge every instance into one.
      d.reason = "unknown schema '" + schema->name + "': topic '" + channel.topic +
                 "' is not one of the rig's, its instance keys cannot be computed";
    } else if (schema->name != rig->type_name) {
      d.reason = "unknown schema '" + schema->name + "': topic '" + channel.topic + "' carries " +
                 rig->type_name + " on the rig";
    } else {
      d.kind = ChannelDecision::Kind::kReplay;
    }
    decisions.push_back(std::move(d));
  }
  return decisions;
}

std::vector<std::string> unmatched_topics(const mcap::FileInfo& info,
                                          const std::set<std::string>& topic_filter) {
  std::vector<std::string> missing;
  for (const std::string& topic : topic_filter) {
    const bool found =
        std::any_of(info.channels.begin(), info.channels.end(),
                    [&](const mcap::Channel& channel) { return channel.topic == topic; });
    if (!found) missing.push_back(topic);
  }
  return missing;
}

ReplayWindow replay_window(const mcap::FileInfo& info, double start_offset_s, double duration_s) {
  ReplayWindow window;
  const auto offset_ns =
      static_cast<std::uint64_t>(std::llround(std::max(0.0, start_offset_s) * 1e9));
  window.start_ns = info.start_time_ns + offset_ns;
  if (duration_s > 0.0) {
    window.end_ns = window.start_ns + static_cast<std::uint64_t>(std::llround(duration_s * 1e9));
  }
  return window;
}

std::int64_t Pacer::deadline_ns(std::uint64_t log_time_ns, std::int64_t now_ns) {
  if (rate_ <= 0.0) return now_ns;
  if (!anchor_) anchor_ = Anchor{log_time_ns, now_ns};
  // A message older than the anchor (ties in a merged file) goes at once.
  if (log_time_ns <= anchor_->log_time_ns) return anchor_->wall_ns;
  const double offset = static_cast<double>(log_time_ns - anchor_->log_time_ns) / rate_;
  return anchor_->wall_ns + static_cast<std::int64_t>(std::llround(offset));
}

std::int64_t TimingStats::quantile_ns(double q) const {
  if (errors_.empty()) return 0;
  std::vector<std::int64_t> sorted = errors_;
  std::sort(sorted.begin(), sorted.end());
  const double clamped = std::clamp(q, 0.0, 1.0);
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  auto rank = static_cast<std::size_t>(std::ceil(clamped * static_cast<double>(sorted.size())));
  if (rank == 0) rank = 1;
  return sorted[rank - 1];
}

std::int64_t TimingStats::max_ns() const {
  if (errors_.empty()) return 0;
  return *std::max_element(errors_.begin(), errors_.end());
}

}  // namespace mwd::recorder
