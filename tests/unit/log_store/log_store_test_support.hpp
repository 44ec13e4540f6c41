#pragma once
// Shared by the log store tests: the temporary directory, raw SQLite access to the files the store
// writes (so tests check the file itself, not only what the store says), attitude builders.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mwd/log_store/log_store.hpp"
#include "mwd/messages/messages.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd::log_store::test {

using mwd::test::TempDir;

// A store file in a fresh directory, for the LogStore tests (one fixture for every file of them).
class LogStoreTest : public ::testing::Test {
 protected:
  TempDir dir_;
  std::string path_ = dir_.file("attitude.db");
};

// Opens (and creates or migrates) the store at path; null, with a test failure, when it fails.
inline std::unique_ptr<LogStore> open_or_fail(const std::string& path, int busy_timeout_ms = 5000) {
  LogStoreConfig config;
  config.path = path;
  config.busy_timeout_ms = busy_timeout_ms;
  auto store = LogStore::open(config);
  EXPECT_TRUE(store.ok()) << store.status().message();
  return store.ok() ? std::move(store).value() : nullptr;
}

// A plain SQLite connection of the test's own, beside the store's.
class RawDb {
 public:
  explicit RawDb(const std::string& path, int busy_timeout_ms = 5000) {
    if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
        SQLITE_OK) {
      ADD_FAILURE() << "cannot open " << path << ": " << sqlite3_errmsg(db_);
    }
    sqlite3_busy_timeout(db_, busy_timeout_ms);
  }
  ~RawDb() { sqlite3_close_v2(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;

  void exec(const std::string& sql) {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      ADD_FAILURE() << "SQL failed: " << sql << ": " << (message ? message : "?");
    }
    sqlite3_free(message);
  }
  // Every row of a query, each column as text ("NULL" for NULL).
  std::vector<std::vector<std::string>> rows(const std::string& sql) {
    std::vector<std::vector<std::string>> result;
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
      ADD_FAILURE() << "SQL failed: " << sql << ": " << sqlite3_errmsg(db_);
      return result;
    }
    while (sqlite3_step(statement) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int i = 0; i < sqlite3_column_count(statement); ++i) {
        const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(statement, i));
        row.push_back(text ? text : "NULL");
      }
      result.push_back(row);
    }
    sqlite3_finalize(statement);
    return result;
  }
  std::string scalar(const std::string& sql) {
    const auto result = rows(sql);
    return result.empty() || result[0].empty() ? std::string("<no row>") : result[0][0];
  }

 private:
  sqlite3* db_ = nullptr;
};

// An attitude with every field defined and distinct, derived from (tool, sequence).
inline messages::AttitudeMsg make_attitude(const std::string& tool_id, std::uint64_t sequence,
                                           std::int64_t t_sample_ns) {
  messages::AttitudeMsg a;
  a.tool_id = tool_id;
  a.sequence = sequence;
  a.t_sample_ns = t_sample_ns;
  const double s = static_cast<double>(sequence);
  a.inclination_deg = 10.0 + s * 1e-3;
  a.azimuth_magnetic_deg = 120.25 + s * 1e-3;
  a.azimuth_true_deg = 122.75 + s * 1e-3;
  a.azimuth_grid_deg = 122.5 + s * 1e-3;
  a.toolface_deg = 45.125;
  a.toolface_kind = 0;
  a.gravity_toolface_deg = 45.125;
  a.magnetic_toolface_deg = 167.375;
  a.total_field_nT = 50123.5;
  a.total_gravity_g = 1.0001;
  a.dip_deg = 66.5;
  a.qc = 0;
  a.model = "exact";
  return a;
}

}  // namespace mwd::log_store::test
