#pragma once
// The attitude log: an SQLite file in WAL mode, one row per attitude solution, and the survey
// stations detected from them. Its schema is versioned (PRAGMA user_version) and migrated forward
// on open, one transaction per migration.
//
// What can fail, always as a Status (never an exception):
//   open  kIoError          the file cannot be opened or created (missing or unwritable
//                           directory; missing file when read-only), or SQLite fails
//         kParseError       the file is not an SQLite database, or is one that is not a log store
//         kInvalidArgument  its schema version is newer than this build knows, or the path is empty
//   append, query, ...      kIoError with SQLite's message and result code name (e.g.
//                           "database is locked (SQLITE_BUSY)", "database or disk is full
//                           (SQLITE_FULL)"): the caller may retry the same call.
// A LogStore holds one SQLite connection: use it from one thread at a time.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/messages/messages.hpp"
#include "mwd/messages/sequence_gaps.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace mwd::log_store {

// The schema this build writes. Version 1: the attitude table and its (tool_id, t_sample_ns)
// index. Version 2: the survey_station table. Version 3: one row per solution. Version 4:
// survey depth, exclusion and the edit trail. Version 5: each row's reference_source. Version 6:
// the sequence gaps (sequence_gap) and each tool's last sequence (sequence_track).
inline constexpr int kLatestSchemaVersion = 6;

struct LogStoreConfig {
  std::string path;
  int busy_timeout_ms = 5000;  // how long a write waits for another connection's lock
  // Read-only: the file must exist and already be a log store; nothing is created, migrated or
  // written (an older schema version is read as it is).
  bool read_only = false;
};

// One logged attitude: the message as it arrived, its row id and when it was written.
struct StoredAttitude {
  std::int64_t row_id = 0;
  std::int64_t t_logged_ns = 0;  // wall clock (ns since the Unix epoch) of the write
  messages::AttitudeMsg attitude;
};

// One logged survey station. station.measured_depth_m is its depth (NaN: none yet);
// depth_source says where it came from: "rig" (the rig's depth topic), "manual" (entered by
// hand), "none".
struct StoredSurveyStation {
  std::int64_t row_id = 0;
  std::int64_t t_logged_ns = 0;
  messages::SurveyStationMsg station;
  std::string depth_source = "none";
  bool excluded = false;
  std::string exclude_reason;
};

// One edit of a survey station, kept for good: what changed, from what to what, and why.
struct SurveyStationEdit {
  std::int64_t station_id = 0;
  std::int64_t t_edited_ns = 0;
  std::string what;  // "exclude", "include", "depth"
  std::string old_value;
  std::string new_value;
  std::string reason;
};

// Sequences of a tool missing from the log: never logged, though later ones were (see
// messages::SequenceGaps for what counts as missing, as filled, as a restart).
struct StoredSequenceGap {
  std::string tool_id;
  messages::SequenceGap gap;
};

// What the store holds for one tool.
struct ToolSummary {
  std::string tool_id;
  std::uint64_t count = 0;
  std::int64_t t_first_ns = 0;  // earliest and latest t_sample_ns
  std::int64_t t_last_ns = 0;
};

// Whether the file system that holds `path` has (almost) no space left: under 64 KiB, less
// than opening a store takes (its -shm file alone is 32 KiB). What tells a store that cannot
// be opened for now from one that cannot be used at all.
bool file_system_full(const std::string& path);

class LogStore {
 public:
  // Opens (creating when absent, unless read-only) and migrates to kLatestSchemaVersion;
  // sets journal_mode=WAL and synchronous=NORMAL.
  static core::Result<std::unique_ptr<LogStore>> open(const LogStoreConfig& config);

  ~LogStore();
  LogStore(const LogStore&) = delete;
  LogStore& operator=(const LogStore&) = delete;

  // Writes the whole batch in one transaction, each row stamped with the same wall-clock time;
  // on failure nothing of it is written. Undefined (NaN) values are stored as NULL. Sequence
  // numbers are stored as their 64-bit pattern (values above 2^63 read back exactly but sort
  // as negative). In the same transaction each tool's sequence gaps are kept up to date: a
  // sequence skipped opens a gap, a late one fills it (messages::SequenceGaps). The tracker lives
  // in this connection, loaded on open: one process appends attitudes to a file at a time (the
  // gateway), as the rig runs it.
  core::Status append(const std::vector<messages::AttitudeMsg>& batch);
  // A station already stored (same tool, t_first_ns and t_last_ns) is not stored again.
  core::Status append_survey_station(const messages::SurveyStationMsg& station);

  // Survey edits: a bad survey is excluded (it stays, marked, with the reason), included again,
  // or given its measured depth by hand. Each is recorded in the edit trail. Fail with
  // kInvalidArgument for an unknown station id, an empty reason, a depth that is not a finite
  // number >= 0, or a read-only store.
  core::Status exclude_survey_station(std::int64_t station_id, const std::string& reason);
  core::Status include_survey_station(std::int64_t station_id, const std::string& reason);
  core::Status set_survey_station_depth(std::int64_t station_id, double measured_depth_m,
                                        const std::string& reason);
  // The edits of one station (0: of every station), oldest first.
  core::Result<std::vector<SurveyStationEdit>> survey_station_edits(std::int64_t station_id) const;

  // Rows with t_from_ns <= t_sample_ns < t_to_ns (either bound optional), ordered by tool,
  // t_sample_ns, sequence (then row id), at most `limit` of them. NULL reads back as NaN.
  struct Query {
    std::string tool_id;  // empty = all tools
    std::optional<std::int64_t> t_from_ns;
    std::optional<std::int64_t> t_to_ns;
    std::optional<std::size_t> limit;
  };
  core::Result<std::vector<StoredAttitude>> query(const Query& query) const;
  // The same rows, one at a time, without holding them all in memory. The visitor returns
  // false to stop early (that is not a failure).
  core::Status for_each(const Query& query,
                        const std::function<bool(const StoredAttitude&)>& visit) const;
  // Survey stations by tool and t_last_ns range, ordered by tool and t_last_ns.
  core::Result<std::vector<StoredSurveyStation>> query_survey_stations(const Query& query) const;

  // Number of attitude rows (of one tool, or all when tool_id is empty).
  core::Result<std::uint64_t> count(const std::string& tool_id = {}) const;
  // The tools present, sorted by id, with their row counts and time spans.
  core::Result<std::vector<ToolSummary>> tool_summaries() const;
  core::Result<std::vector<std::string>> tools() const;

  // The open gaps (of one tool, or all when tool_id is empty), ordered by tool and sample time.
  // A read-only store older than version 6 has no gap table: its gaps are found in its rows as
  // the migration to version 6 would find them.
  core::Result<std::vector<StoredSequenceGap>> sequence_gaps(const std::string& tool_id = {}) const;
  // The writer's view of the same (kept in memory, updated by append), and a number that changes
  // whenever a gap opens, shrinks or goes.
  const messages::SequenceGaps& gap_tracker() const { return tracker_; }
  std::uint64_t gap_revision() const { return gap_revision_; }

  core::Result<int> schema_version() const;
  const std::string& path() const { return path_; }
  bool read_only() const { return read_only_; }

 private:
  LogStore(sqlite3* db, std::string path, bool read_only);
  // One audited edit in one transaction: UPDATE ... SET set_sql WHERE id = ?1 (bind_new binds
  // ?2...), and its line in survey_station_edit.
  core::Status edit_survey_station(std::int64_t station_id, const std::string& what,
                                   const std::string& set_sql,
                                   const std::function<int(sqlite3_stmt*)>& bind_new,
                                   const std::string& new_value, const std::string& reason);

  // Loads the tracker from sequence_track and sequence_gap (a writable store, on open).
  core::Status load_gap_tracker();
  // Writes the track of each tool given, and its gaps where marked true (inside append's
  // transaction).
  core::Status store_tracks(const std::map<std::string, bool>& tools);

  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_attitude_ = nullptr;  // prepared once, reused by every append
  std::string path_;
  bool read_only_ = false;
  messages::SequenceGaps tracker_;
  std::uint64_t gap_revision_ = 0;
};

}  // namespace mwd::log_store
