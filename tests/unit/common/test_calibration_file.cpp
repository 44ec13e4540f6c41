#include "mwd/common/calibration_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "mwd/test/temp_dir.hpp"

namespace mwd::common {
namespace {

namespace fs = std::filesystem;
using core::MagCalibration;
using core::StatusCode;

class CalibrationFileTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }

  std::size_t entries_in_dir() const {
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_.path()), fs::directory_iterator()));
  }

  static MagCalibration sample_calibration(double seed) {
    MagCalibration calibration;
    calibration.method = "ellipsoid";
    calibration.offset_counts << 39.0 + seed / 3.0, -19.5, 10.4;
    calibration.matrix << 71.2 + seed, 0.3, -0.1 / 7.0, 0.3, 82.7, 1.0 / 3.0, -0.1 / 7.0, 1.0 / 3.0,
        76.1;
    return calibration;
  }

  mwd::test::TempDir dir_{"mwd-calfile"};
};

TEST_F(CalibrationFileTest, round_trips_a_calibration_exactly) {
  // GIVEN a calibration WHEN saved and loaded
  const MagCalibration saved = sample_calibration(0.125);
  ASSERT_TRUE(save_calibration_file(path("tool7.json"), saved).ok());
  const auto loaded = load_calibration_file(path("tool7.json"));
  // THEN it comes back bit for bit, and no temporary file is left behind
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->method, saved.method);
  EXPECT_EQ(loaded->offset_counts, saved.offset_counts);
  EXPECT_EQ(loaded->matrix, saved.matrix);
  EXPECT_EQ(entries_in_dir(), 1u);
}

TEST_F(CalibrationFileTest, save_replaces_an_existing_file) {
  // GIVEN a saved calibration WHEN another is saved to the same path
  ASSERT_TRUE(save_calibration_file(path("cal.json"), sample_calibration(1.0)).ok());
  ASSERT_TRUE(save_calibration_file(path("cal.json"), sample_calibration(2.0)).ok());
  // THEN the file holds the second one, readable by other services, and nothing else is left
  const auto loaded = load_calibration_file(path("cal.json"));
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->matrix, sample_calibration(2.0).matrix);
  EXPECT_EQ(entries_in_dir(), 1u);
  struct stat st {};
  ASSERT_EQ(::stat(path("cal.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(CalibrationFileTest, missing_file_gives_io_error_with_path_and_reason) {
  // GIVEN no file WHEN loaded THEN kIoError naming the path and the system's reason
  const std::string missing = path("absent.json");
  const auto loaded = load_calibration_file(missing);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kIoError);
  const std::string message = loaded.status().message();
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

TEST_F(CalibrationFileTest, directory_gives_io_error) {
  // GIVEN a path that is a directory WHEN loaded THEN kIoError, not a parse error
  const auto loaded = load_calibration_file(dir_.path());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kIoError);
  EXPECT_NE(loaded.status().message().find("Is a directory"), std::string::npos)
      << loaded.status().message();
}

TEST_F(CalibrationFileTest, unreadable_file_gives_io_error) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads files whatever their mode";
  // GIVEN a file nobody may read WHEN loaded THEN kIoError with the reason
  ASSERT_TRUE(save_calibration_file(path("locked.json"), sample_calibration(0.0)).ok());
  ASSERT_EQ(::chmod(path("locked.json").c_str(), 0), 0);
  const auto loaded = load_calibration_file(path("locked.json"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kIoError);
  EXPECT_NE(loaded.status().message().find("Permission denied"), std::string::npos)
      << loaded.status().message();
}

TEST_F(CalibrationFileTest, save_into_missing_directory_gives_io_error) {
  // GIVEN a directory that does not exist WHEN saved into THEN kIoError naming the path
  const std::string target = path("no/such/dir/cal.json");
  const auto status = save_calibration_file(target, sample_calibration(0.0));
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(status.message().find(target), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("No such file or directory"), std::string::npos)
      << status.message();
}

TEST_F(CalibrationFileTest, bad_content_gives_parse_error_with_path) {
  // GIVEN a file that is not a calibration WHEN loaded THEN kParseError naming file and fault
  std::ofstream(path("bad.json")) << R"({"format": "something-else", "version": 1})";
  const auto loaded = load_calibration_file(path("bad.json"));
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kParseError);
  const std::string message = loaded.status().message();
  EXPECT_NE(message.find(path("bad.json")), std::string::npos) << message;
  EXPECT_NE(message.find("missing key \"method\""), std::string::npos) << message;
}

}  // namespace
}  // namespace mwd::common
