#pragma once
// Which sequence numbers of each tool are missing, as ranges: what a reader of a per-tool
// numbered stream (the solver's raw samples, the log store's attitudes) saw skipped. Pure logic,
// the standard library only.
//
// Per tool it keeps the current run's last sequence and its sample time, and the open gaps, each
// with the sample times either side of it. For a sequence s with sample time t:
//   - the first sequence of a tool starts its run: nothing before it counts as missing (a reader
//     started late is not a gap);
//   - s = last + 1 continues the run;
//   - s > last + 1 (t not before the last one's) opens the gap [last + 1, s - 1];
//   - s inside an open gap with t between the gap's neighbours' times (inclusive) fills it: the
//     gap shrinks, splits in two, or goes (a late re-delivery);
//   - s <= last with t after the last one's is a restart of the tool's numbering (an acquisition
//     restarted from 0, a tool booted): a new run starts at s, no gap is opened, and the old
//     run's gaps stay (they are still missing) but only a sample of their time can fill them;
//   - anything else is a sample already seen, or one older than the run (a duplicate, ignored).
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace mwd::messages {

struct SequenceGap {
  std::uint64_t first = 0;  // the first and last missing sequence, inclusive
  std::uint64_t last = 0;
  std::int64_t t_before_ns = 0;  // sample time of the sequence before it (first - 1)
  std::int64_t t_after_ns = 0;   // sample time of the sequence after it (last + 1)
  std::int64_t t_detected_ns = 0;
  std::uint64_t size() const { return last - first + 1; }
  bool operator==(const SequenceGap& o) const {
    return first == o.first && last == o.last && t_before_ns == o.t_before_ns &&
           t_after_ns == o.t_after_ns && t_detected_ns == o.t_detected_ns;
  }
};

struct SequenceTrack {
  std::uint64_t last_sequence = 0;
  std::int64_t last_t_sample_ns = 0;
  std::vector<SequenceGap> gaps;  // ordered by sample time (oldest first)
};

enum class SequenceEvent { kFirst, kNext, kGapOpened, kGapFilled, kRestart, kDuplicate };

class SequenceGaps {
 public:
  // One sequence of `tool` with its sample time, seen at now_ns (the detection time of a gap).
  SequenceEvent observe(const std::string& tool, std::uint64_t sequence, std::int64_t t_sample_ns,
                        std::int64_t now_ns) {
    auto found = tracks_.find(tool);
    if (found == tracks_.end()) {
      tracks_.emplace(tool, SequenceTrack{sequence, t_sample_ns, {}});
      return SequenceEvent::kFirst;
    }
    SequenceTrack& track = found->second;
    if (sequence > track.last_sequence && t_sample_ns >= track.last_t_sample_ns) {
      const bool next = sequence == track.last_sequence + 1;
      if (!next) {
        track.gaps.push_back(SequenceGap{track.last_sequence + 1, sequence - 1,
                                         track.last_t_sample_ns, t_sample_ns, now_ns});
      }
      track.last_sequence = sequence;
      track.last_t_sample_ns = t_sample_ns;
      return next ? SequenceEvent::kNext : SequenceEvent::kGapOpened;
    }
    if (fill(track, sequence, t_sample_ns)) return SequenceEvent::kGapFilled;
    if (sequence <= track.last_sequence && t_sample_ns > track.last_t_sample_ns) {
      track.last_sequence = sequence;
      track.last_t_sample_ns = t_sample_ns;
      return SequenceEvent::kRestart;
    }
    return SequenceEvent::kDuplicate;
  }

  // A tool's state as stored earlier (a log store reopened).
  void restore(const std::string& tool, SequenceTrack track) { tracks_[tool] = std::move(track); }
  void forget(const std::string& tool) { tracks_.erase(tool); }
  // The tool's state; null before its first sequence.
  const SequenceTrack* track(const std::string& tool) const {
    const auto found = tracks_.find(tool);
    return found == tracks_.end() ? nullptr : &found->second;
  }

  const std::map<std::string, SequenceTrack>& tracks() const { return tracks_; }
  std::vector<SequenceGap> gaps(const std::string& tool) const {
    const auto found = tracks_.find(tool);
    return found == tracks_.end() ? std::vector<SequenceGap>{} : found->second.gaps;
  }
  std::uint64_t missing() const {
    std::uint64_t n = 0;
    for (const auto& [tool, track] : tracks_) {
      for (const SequenceGap& gap : track.gaps) n += gap.size();
    }
    return n;
  }
  std::size_t gap_count() const {
    std::size_t n = 0;
    for (const auto& [tool, track] : tracks_) n += track.gaps.size();
    return n;
  }

  // "tool-1:600-899,1200;tool-2:5-9" (a one-sequence gap is its number alone), at most
  // max_ranges ranges, then "...(+N)" for the ranges left out; "" when nothing is missing.
  std::string describe(std::size_t max_ranges = 20) const {
    return describe_tracks(tracks_, max_ranges);
  }

  static std::string describe_tracks(const std::map<std::string, SequenceTrack>& tracks,
                                     std::size_t max_ranges) {
    std::ostringstream out;
    std::size_t shown = 0, left = 0;
    for (const auto& [tool, track] : tracks) {
      if (track.gaps.empty()) continue;
      bool named = false;
      for (const SequenceGap& gap : track.gaps) {
        if (shown == max_ranges) {
          ++left;
          continue;
        }
        if (!named) {
          out << (shown == 0 ? "" : ";") << tool << ':';
          named = true;
        } else {
          out << ',';
        }
        out << gap.first;
        if (gap.last != gap.first) out << '-' << gap.last;
        ++shown;
      }
    }
    if (left > 0) out << ";...(+" << left << ")";
    return out.str();
  }

 private:
  static bool fill(SequenceTrack& track, std::uint64_t sequence, std::int64_t t_sample_ns) {
    for (auto it = track.gaps.begin(); it != track.gaps.end(); ++it) {
      SequenceGap& gap = *it;
      if (sequence < gap.first || sequence > gap.last) continue;
      if (t_sample_ns < gap.t_before_ns || t_sample_ns > gap.t_after_ns) continue;
      if (gap.first == gap.last) {
        track.gaps.erase(it);
      } else if (sequence == gap.first) {
        gap.first = sequence + 1;
        gap.t_before_ns = t_sample_ns;
      } else if (sequence == gap.last) {
        gap.last = sequence - 1;
        gap.t_after_ns = t_sample_ns;
      } else {
        SequenceGap later = gap;
        later.first = sequence + 1;
        later.t_before_ns = t_sample_ns;
        gap.last = sequence - 1;
        gap.t_after_ns = t_sample_ns;
        track.gaps.insert(it + 1, later);
      }
      return true;
    }
    return false;
  }

  std::map<std::string, SequenceTrack> tracks_;
};

}  // namespace mwd::messages
