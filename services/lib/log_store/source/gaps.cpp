// The log store's sequence gaps: the tracker's state in sequence_track and sequence_gap, loaded on
// open and written in append's transaction.
#include <sqlite3.h>

#include <string>
#include <vector>

#include "mwd/log_store/log_store.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {
namespace {

// The gaps of a store older than version 6, found in its rows as migration 6 finds them (a copy:
// the migration's text is released and must not change with this one).
constexpr const char* kGapsOfRows = R"sql(
SELECT tool_id, sequence + 1, next_sequence - 1, t_sample_ns, next_t_sample_ns, next_t_logged_ns
FROM (SELECT tool_id, sequence, t_sample_ns,
             lead(sequence) OVER w AS next_sequence,
             lead(t_sample_ns) OVER w AS next_t_sample_ns,
             lead(t_logged_ns) OVER w AS next_t_logged_ns
      FROM attitude WINDOW w AS (PARTITION BY tool_id ORDER BY t_sample_ns, sequence, id))
WHERE next_sequence > sequence + 1 AND (?1 = '' OR tool_id = ?1)
ORDER BY tool_id, t_sample_ns)sql";

constexpr const char* kGapsOfTable = R"sql(
SELECT tool_id, first_missing, last_missing, t_before_ns, t_after_ns, t_detected_ns
FROM sequence_gap WHERE ?1 = '' OR tool_id = ?1 ORDER BY tool_id, t_before_ns, id)sql";

messages::SequenceGap read_gap(sqlite3_stmt* s, int column) {
  messages::SequenceGap gap;
  gap.first = static_cast<std::uint64_t>(sqlite3_column_int64(s, column));
  gap.last = static_cast<std::uint64_t>(sqlite3_column_int64(s, column + 1));
  gap.t_before_ns = sqlite3_column_int64(s, column + 2);
  gap.t_after_ns = sqlite3_column_int64(s, column + 3);
  gap.t_detected_ns = sqlite3_column_int64(s, column + 4);
  return gap;
}

}  // namespace

core::Result<std::vector<StoredSequenceGap>> LogStore::sequence_gaps(
    const std::string& tool_id) const {
  auto version = schema_version();
  if (!version.ok()) return version.status();
  auto statement = detail::prepare(db_, *version >= 6 ? kGapsOfTable : kGapsOfRows);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "reading the sequence gaps of " + path_;
  if (const int rc = detail::bind_text(s, 1, tool_id); rc != SQLITE_OK) {
    return detail::sqlite_error(db_, rc, what);
  }
  std::vector<StoredSequenceGap> gaps;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return gaps;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    gaps.push_back({detail::column_text(s, 0), read_gap(s, 1)});
  }
}

core::Status LogStore::load_gap_tracker() {
  auto tracks = detail::prepare(
      db_, "SELECT tool_id, last_sequence, last_t_sample_ns FROM sequence_track ORDER BY tool_id");
  if (!tracks.ok()) return tracks.status();
  const std::string what = "reading the sequence tracks of " + path_;
  for (;;) {
    const int rc = sqlite3_step(tracks->get());
    if (rc == SQLITE_DONE) break;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    messages::SequenceTrack track;
    track.last_sequence = static_cast<std::uint64_t>(sqlite3_column_int64(tracks->get(), 1));
    track.last_t_sample_ns = sqlite3_column_int64(tracks->get(), 2);
    tracker_.restore(detail::column_text(tracks->get(), 0), std::move(track));
  }
  auto gaps = sequence_gaps();
  if (!gaps.ok()) return gaps.status();
  for (const StoredSequenceGap& stored : gaps.value()) {
    const messages::SequenceTrack* known = tracker_.track(stored.tool_id);
    // A gap always has a track (both are written together); a hand-edited file may not.
    messages::SequenceTrack track =
        known ? *known : messages::SequenceTrack{stored.gap.last + 1, stored.gap.t_after_ns, {}};
    track.gaps.push_back(stored.gap);
    tracker_.restore(stored.tool_id, std::move(track));
  }
  return {};
}

core::Status LogStore::store_tracks(const std::map<std::string, bool>& tools) {
  if (tools.empty()) return {};
  const std::string what = "writing the sequence gaps of " + path_;
  auto upsert = detail::prepare(
      db_,
      "INSERT INTO sequence_track (tool_id, last_sequence, last_t_sample_ns) VALUES (?1, ?2, ?3) "
      "ON CONFLICT (tool_id) DO UPDATE SET last_sequence = ?2, last_t_sample_ns = ?3");
  if (!upsert.ok()) return upsert.status();
  auto remove = detail::prepare(db_, "DELETE FROM sequence_gap WHERE tool_id = ?1");
  if (!remove.ok()) return remove.status();
  auto insert = detail::prepare(
      db_,
      "INSERT INTO sequence_gap (tool_id, first_missing, last_missing, t_before_ns, t_after_ns, "
      "t_detected_ns) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
  if (!insert.ok()) return insert.status();
  const auto step = [&](sqlite3_stmt* s) -> core::Status {
    const int rc = sqlite3_step(s);
    sqlite3_reset(s);
    if (rc != SQLITE_DONE) return detail::sqlite_error(db_, rc, what);
    return {};
  };
  for (const auto& [tool, gaps_changed] : tools) {
    const messages::SequenceTrack* track = tracker_.track(tool);
    if (track == nullptr) continue;
    sqlite3_stmt* s = upsert->get();
    detail::bind_text(s, 1, tool);
    sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(track->last_sequence));
    sqlite3_bind_int64(s, 3, track->last_t_sample_ns);
    if (auto status = step(s); !status.ok()) return status;
    if (!gaps_changed) continue;
    // Rewritten whole: a tool has few gaps, and a fill may split one in two.
    detail::bind_text(remove->get(), 1, tool);
    if (auto status = step(remove->get()); !status.ok()) return status;
    for (const messages::SequenceGap& gap : track->gaps) {
      s = insert->get();
      detail::bind_text(s, 1, tool);
      sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(gap.first));
      sqlite3_bind_int64(s, 3, static_cast<sqlite3_int64>(gap.last));
      sqlite3_bind_int64(s, 4, gap.t_before_ns);
      sqlite3_bind_int64(s, 5, gap.t_after_ns);
      sqlite3_bind_int64(s, 6, gap.t_detected_ns);
      if (auto status = step(s); !status.ok()) return status;
    }
  }
  return {};
}

}  // namespace mwd::log_store
