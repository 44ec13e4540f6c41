#pragma once
// Follows the log store's attitude table as it grows: each update() reads only the rows added
// since the last one (rows are appended; their id only grows), so a run of an hour checks what
// is new after each kill instead of reading millions of rows again.

#include <sqlite3.h>

#include <cstdint>
#include <set>
#include <string>
#include <utility>

#include "chaos_observer.hpp"

namespace mwd::test {

class LogFollower {
 public:
  explicit LogFollower(std::string path) : path_(std::move(path)) {}
  ~LogFollower() { close(); }
  LogFollower(const LogFollower&) = delete;
  LogFollower& operator=(const LogFollower&) = delete;

  // Reads the new rows; empty on success, else why not (the file may not exist yet).
  std::string update() {
    if (db_ == nullptr &&
        sqlite3_open_v2(path_.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
      const std::string error = db_ != nullptr ? sqlite3_errmsg(db_) : "out of memory";
      close();
      return path_ + ": " + error;
    }
    sqlite3_stmt* rows = nullptr;
    if (sqlite3_prepare_v2(db_,
                           "SELECT id, tool_id, sequence, t_sample_ns FROM attitude WHERE id > ? "
                           "ORDER BY id",
                           -1, &rows, nullptr) != SQLITE_OK) {
      const std::string error = sqlite3_errmsg(db_);
      close();  // the table may not be there yet: open again next time
      return path_ + ": " + error;
    }
    sqlite3_bind_int64(rows, 1, last_id_);
    int step = SQLITE_ROW;
    while ((step = sqlite3_step(rows)) == SQLITE_ROW) {
      last_id_ = sqlite3_column_int64(rows, 0);
      const auto* tool = reinterpret_cast<const char*>(sqlite3_column_text(rows, 1));
      const AttitudeKey key{tool != nullptr ? tool : "",
                            static_cast<std::uint64_t>(sqlite3_column_int64(rows, 2)),
                            sqlite3_column_int64(rows, 3)};
      if (!keys_.insert(key).second) ++duplicates_;
    }
    std::string error = step == SQLITE_DONE ? "" : path_ + ": " + sqlite3_errmsg(db_);
    sqlite3_finalize(rows);
    return error;
  }

  bool holds(const AttitudeKey& key) const { return keys_.count(key) != 0; }
  std::size_t rows() const { return keys_.size() + duplicates_; }
  std::size_t duplicates() const { return duplicates_; }

 private:
  void close() {
    if (db_ != nullptr) sqlite3_close(db_);
    db_ = nullptr;
  }

  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_int64 last_id_ = 0;
  std::set<AttitudeKey> keys_;
  std::size_t duplicates_ = 0;
};

}  // namespace mwd::test
