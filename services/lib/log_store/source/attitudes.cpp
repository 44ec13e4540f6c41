#include "mwd/log_store/log_store.hpp"

#include <sqlite3.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "attitude_rows.hpp"
#include "sqlite_util.hpp"

namespace mwd::log_store {

using detail::attitude_where;
using detail::bind_attitude_values;
using detail::bind_query;
using detail::kAttitudeValueColumns;
using detail::read_attitude_values;
using detail::rollback_if_open;
using detail::wall_clock_ns;

core::Status LogStore::append(const std::vector<messages::AttitudeMsg>& batch) {
  if (read_only_) {
    return core::Status{core::StatusCode::kInvalidArgument, path_ + " is open read-only"};
  }
  if (batch.empty()) return {};
  const std::string what = "writing " + std::to_string(batch.size()) + " attitudes to " + path_;
  if (auto s = detail::exec(db_, "BEGIN IMMEDIATE", what); !s.ok()) return s;
  const std::int64_t t_logged_ns = wall_clock_ns();
  // The tracker as it was before this batch, per tool touched: restored if the batch fails, so
  // that the retried batch is seen afresh.
  std::map<std::string, std::optional<messages::SequenceTrack>> before;
  std::map<std::string, bool> gaps_changed;  // per tool touched: whether its gaps changed
  const auto restore = [&] {
    for (auto& [tool, track] : before) {
      if (track) {
        tracker_.restore(tool, std::move(*track));
      } else {
        tracker_.forget(tool);
      }
    }
  };
  sqlite3_stmt* s = insert_attitude_;
  for (const messages::AttitudeMsg& a : batch) {
    sqlite3_reset(s);
    int rc = detail::bind_text(s, 1, a.tool_id);
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 2, static_cast<sqlite3_int64>(a.sequence));
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 3, a.t_sample_ns);
    if (rc == SQLITE_OK) rc = sqlite3_bind_int64(s, 4, t_logged_ns);
    if (rc == SQLITE_OK) rc = bind_attitude_values(s, 5, a);
    if (rc == SQLITE_OK) rc = sqlite3_step(s);
    if (rc != SQLITE_DONE) {
      core::Status status = detail::sqlite_error(db_, rc, what);
      sqlite3_reset(s);
      rollback_if_open(db_);
      restore();
      return status;
    }
    // A row already logged (the same solution again) was ignored and says nothing new.
    if (sqlite3_changes(db_) == 0) continue;
    if (auto [it, added] = before.try_emplace(a.tool_id); added) {
      if (const messages::SequenceTrack* track = tracker_.track(a.tool_id)) it->second = *track;
    }
    const messages::SequenceEvent event =
        tracker_.observe(a.tool_id, a.sequence, a.t_sample_ns, t_logged_ns);
    bool& changed = gaps_changed[a.tool_id];
    changed = changed || event == messages::SequenceEvent::kGapOpened ||
              event == messages::SequenceEvent::kGapFilled;
  }
  sqlite3_reset(s);
  core::Status status = store_tracks(gaps_changed);
  if (status.ok()) status = detail::exec(db_, "COMMIT", what);
  if (!status.ok()) {
    rollback_if_open(db_);
    restore();
    return status;
  }
  for (const auto& [tool, changed] : gaps_changed) {
    if (changed) {
      ++gap_revision_;
      break;
    }
  }
  return {};
}

core::Status LogStore::for_each(const Query& query,
                                const std::function<bool(const StoredAttitude&)>& visit) const {
  auto version = schema_version();
  if (!version.ok()) return version.status();
  std::string sql = std::string("SELECT id, tool_id, sequence, t_sample_ns, t_logged_ns, ") +
                    detail::attitude_value_columns(*version) + " FROM attitude" +
                    attitude_where(query, "t_sample_ns") +
                    " ORDER BY tool_id, t_sample_ns, sequence, id";
  if (query.limit) sql += " LIMIT :limit";
  auto statement = detail::prepare(db_, sql);
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "querying " + path_;
  if (const int rc = bind_query(s, query); rc != SQLITE_OK)
    return detail::sqlite_error(db_, rc, what);
  StoredAttitude row;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return {};
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
    row.row_id = sqlite3_column_int64(s, 0);
    row.attitude.tool_id = detail::column_text(s, 1);
    row.attitude.sequence = static_cast<std::uint64_t>(sqlite3_column_int64(s, 2));
    row.attitude.t_sample_ns = sqlite3_column_int64(s, 3);
    row.t_logged_ns = sqlite3_column_int64(s, 4);
    read_attitude_values(s, 5, row.attitude);
    if (!visit(row)) return {};
  }
}

core::Result<std::vector<StoredAttitude>> LogStore::query(const Query& query) const {
  std::vector<StoredAttitude> rows;
  core::Status status = for_each(query, [&rows](const StoredAttitude& row) {
    rows.push_back(row);
    return true;
  });
  if (!status.ok()) return status;
  return rows;
}

core::Result<std::uint64_t> LogStore::count(const std::string& tool_id) const {
  Query query;
  query.tool_id = tool_id;
  auto statement =
      detail::prepare(db_, "SELECT count(*) FROM attitude" + attitude_where(query, "t_sample_ns"));
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  const std::string what = "counting rows in " + path_;
  if (const int rc = bind_query(s, query); rc != SQLITE_OK)
    return detail::sqlite_error(db_, rc, what);
  if (const int rc = sqlite3_step(s); rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, what);
  return static_cast<std::uint64_t>(sqlite3_column_int64(s, 0));
}

core::Result<std::vector<ToolSummary>> LogStore::tool_summaries() const {
  auto statement =
      detail::prepare(db_,
                      "SELECT tool_id, count(*), min(t_sample_ns), max(t_sample_ns) FROM attitude "
                      "GROUP BY tool_id ORDER BY tool_id");
  if (!statement.ok()) return statement.status();
  sqlite3_stmt* s = statement->get();
  std::vector<ToolSummary> tools;
  for (;;) {
    const int rc = sqlite3_step(s);
    if (rc == SQLITE_DONE) return tools;
    if (rc != SQLITE_ROW) return detail::sqlite_error(db_, rc, "listing tools in " + path_);
    tools.push_back({detail::column_text(s, 0),
                     static_cast<std::uint64_t>(sqlite3_column_int64(s, 1)),
                     sqlite3_column_int64(s, 2), sqlite3_column_int64(s, 3)});
  }
}

core::Result<std::vector<std::string>> LogStore::tools() const {
  auto summaries = tool_summaries();
  if (!summaries.ok()) return summaries.status();
  std::vector<std::string> ids;
  for (const ToolSummary& summary : *summaries) ids.push_back(summary.tool_id);
  return ids;
}

}  // namespace mwd::log_store
