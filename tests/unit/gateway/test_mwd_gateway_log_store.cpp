// mwd-gateway started on a log store it cannot use: each case exits 3 at start with one error
// line that names the file and the reason, before it joins the bus. Real files on real file
// systems: a read-only tmpfs (read-only for root too), a directory, garbage, a truncated
// SQLite file, a store of a newer schema.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mwd/log_store/log_store.hpp"
#include "mwd/serial/test_support/pty_pair.hpp"
#include "mwd/test/process.hpp"
#include "mwd/test/small_fs.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd {
namespace {

using serial::test_support::PtyPair;

// The error lines of a service's stderr.
std::vector<std::string> error_lines(const std::string& err) {
  std::vector<std::string> lines;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (line.find(" error [") != std::string::npos) lines.push_back(line);
  }
  return lines;
}

class GatewayLogStoreStartTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto pty = PtyPair::open();
    ASSERT_TRUE(pty.ok()) << pty.status().message();
    pty_.emplace(std::move(pty).value());
  }

  // Runs the gateway on the store (as `user` when given: setpriv) and checks the one line: file
  // and reason in it.
  void expect_refused(const std::string& store, const std::string& reason,
                      const std::string& user = {}) {
    std::vector<std::string> argv;
    if (!user.empty()) {
      argv = {"/usr/bin/setpriv", "--reuid=" + user, "--regid=nogroup", "--clear-groups", "--"};
    }
    for (const std::string& a :
         {std::string(MWD_GATEWAY_BIN), std::string("--device"), pty_->slave_path(),
          std::string("--tool-id"), std::string("tool-1"), std::string("--log-store"), store}) {
      argv.push_back(a);
    }
    const auto result = test::run_process(argv);
    EXPECT_EQ(result.exit_code, 3) << result.err;
    const std::vector<std::string> errors = error_lines(result.err);
    ASSERT_EQ(errors.size(), 1u) << result.err;
    EXPECT_NE(errors[0].find(store), std::string::npos) << errors[0];
    EXPECT_NE(errors[0].find(reason), std::string::npos) << errors[0];
    // Refused before the bus: the process did not get as far as running.
    EXPECT_EQ(result.err.find("running on domain"), std::string::npos) << result.err;
  }

  // A real log store with rows, closed (checkpointed, no WAL left).
  static void make_store(const std::string& path, int rows) {
    log_store::LogStoreConfig config;
    config.path = path;
    auto store = log_store::LogStore::open(config);
    ASSERT_TRUE(store.ok()) << store.status().message();
    std::vector<messages::AttitudeMsg> batch;
    for (int i = 0; i < rows; ++i) {
      messages::AttitudeMsg a;
      a.tool_id = "tool-1";
      a.sequence = static_cast<std::uint64_t>(i);
      a.t_sample_ns = i * 10'000'000LL;
      a.model = "exact";
      batch.push_back(a);
    }
    ASSERT_TRUE(store.value()->append(batch).ok());
  }

  std::optional<PtyPair> pty_;
  test::TempDir dir_{"mwd-gateway-store"};
};

TEST_F(GatewayLogStoreStartTest, a_store_on_a_read_only_file_system_is_refused_naming_it) {
  // GIVEN a log store on a tmpfs remounted read-only (EROFS binds root too)
  test::SmallFs fs(4 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  make_store(fs.file("log.sqlite"), 10);
  ASSERT_TRUE(fs.remount_read_only()) << std::strerror(errno);
  // THEN the existing file and a new one are both refused, with the reason
  expect_refused(fs.file("log.sqlite"), "Read-only file system");
  expect_refused(fs.file("new.sqlite"), "Read-only file system");
}

TEST_F(GatewayLogStoreStartTest, a_store_its_user_may_not_write_is_refused_naming_it) {
  // GIVEN a gateway run as nobody (as a service user would be), a store owned by root (0644)
  // in a directory nobody may not write (0755)
  ASSERT_EQ(::chmod(dir_.path().c_str(), 0755), 0);
  ASSERT_EQ(::chmod(pty_->slave_path().c_str(), 0666), 0);
  const std::string path = dir_.file("root.sqlite");
  make_store(path, 10);
  // THEN the existing file and a new one are refused, each with its reason
  expect_refused(path, "the file is not writable (Permission denied)", "nobody");
  expect_refused(dir_.file("new.sqlite"), "is not writable (Permission denied)", "nobody");
}

TEST_F(GatewayLogStoreStartTest, a_directory_at_the_store_path_is_refused_naming_it) {
  const std::string path = dir_.file("store.sqlite");
  std::filesystem::create_directory(path);
  expect_refused(path, "it is a directory");
}

TEST_F(GatewayLogStoreStartTest, a_file_of_garbage_is_refused_and_left_alone) {
  const std::string path = dir_.file("garbage.sqlite");
  std::string garbage(8192, '\0');
  for (std::size_t i = 0; i < garbage.size(); ++i) garbage[i] = static_cast<char>(i * 131 + 7);
  std::ofstream(path, std::ios::binary) << garbage;
  expect_refused(path, "is not an SQLite database");
  EXPECT_EQ(std::filesystem::file_size(path), garbage.size());
}

TEST_F(GatewayLogStoreStartTest, a_truncated_store_is_refused_as_damaged) {
  // GIVEN a store of 20000 rows cut to half its size (a copy that stopped short)
  const std::string path = dir_.file("cut.sqlite");
  make_store(path, 20000);
  ASSERT_FALSE(std::filesystem::exists(path + "-wal"));
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size / 2);
  expect_refused(path, "is a damaged SQLite database");
}

TEST_F(GatewayLogStoreStartTest, a_store_of_a_newer_schema_is_refused_naming_both_versions) {
  const std::string path = dir_.file("newer.sqlite");
  make_store(path, 10);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  const std::string bump =
      "PRAGMA user_version = " + std::to_string(log_store::kLatestSchemaVersion + 1);
  ASSERT_EQ(sqlite3_exec(db, bump.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  expect_refused(path, "has log store schema version " +
                           std::to_string(log_store::kLatestSchemaVersion + 1) +
                           ", newer than this build knows");
}

}  // namespace
}  // namespace mwd
