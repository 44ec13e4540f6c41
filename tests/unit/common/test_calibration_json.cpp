// The calibration file's text form: exact round trip, and every malformed text refused with a
// reason.
#include "mwd/common/calibration_json.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace mwd::common {
namespace {

using core::MagCalibration;
using core::StatusCode;

// A valid calibration text, for the parse-failure tests to break one piece at a time.
const char* const kValidJson = R"({
  "format": "mwd-mag-calibration", "version": 1, "method": "ellipsoid",
  "offset_counts": [1.5, -2.25, 3.0],
  "matrix": [[76.9, 0.1, 0.0], [0.1, 77.0, 0.2], [0.0, 0.2, 76.8]]
})";

void expect_parse_error(const std::string& text, const std::string& reason) {
  const auto parsed = mag_calibration_from_json(text);
  ASSERT_FALSE(parsed.ok()) << text;
  EXPECT_EQ(parsed.status().code(), StatusCode::kParseError);
  EXPECT_NE(parsed.status().message().find(reason), std::string::npos)
      << "message: " << parsed.status().message() << "\nexpected to contain: " << reason;
}

// ---- text form ----

// The valid text with its first `from` replaced by `to`.
std::string replaced(const std::string& from, const std::string& to) {
  std::string text = kValidJson;
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(CalibrationJsonTest, json_round_trips_exactly) {
  // GIVEN a calibration with numbers that need all 17 digits
  MagCalibration calibration;
  calibration.method = "ellipsoid";
  calibration.offset_counts << 1.0 / 3.0, -2.0 / 7.0, 1e-300;
  calibration.matrix << 76.92307692307692, 0.1, -1.0 / 9.0, 0.1, 77.0 + 1e-13, 2.0 / 3.0,
      -1.0 / 9.0, 2.0 / 3.0, 1.2345678901234567e10;
  // WHEN written and read back
  const std::string text = to_json(calibration);
  const auto parsed = mag_calibration_from_json(text);
  // THEN every number is bit-identical and the format is tagged
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->method, "ellipsoid");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(parsed->offset_counts(i), calibration.offset_counts(i));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(parsed->matrix(r, c), calibration.matrix(r, c));
  }
  EXPECT_NE(text.find("\"format\": \"mwd-mag-calibration\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"version\": 1"), std::string::npos) << text;
}

TEST(CalibrationJsonTest, json_parses_valid_text_and_ignores_unknown_keys) {
  std::string text = kValidJson;
  text.insert(text.rfind('}'), R"(, "residual_rms_nT": 12.5)");
  const auto parsed = mag_calibration_from_json(text);
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->offset_counts, Eigen::Vector3d(1.5, -2.25, 3.0));
  EXPECT_EQ(parsed->matrix(1, 2), 0.2);
}

TEST(CalibrationJsonTest, json_rejects_text_that_is_not_json) {
  expect_parse_error("", "invalid JSON");
  expect_parse_error("{\"format\": ", "invalid JSON");
  expect_parse_error("offset 1 2 3", "invalid JSON");
  expect_parse_error("[1, 2, 3]", "not a JSON object");
}

TEST(CalibrationJsonTest, json_rejects_wrong_format_or_version) {
  expect_parse_error(replaced("\"mwd-mag-calibration\"", "\"other\""), "format is \"other\"");
  expect_parse_error(replaced("\"mwd-mag-calibration\"", "7"), "format is 7");
  expect_parse_error(replaced("\"version\": 1", "\"version\": 2"), "unsupported version 2");
  expect_parse_error(replaced("\"version\": 1", "\"version\": \"1\""), "unsupported version");
  expect_parse_error(replaced("\"ellipsoid\"", "3"), "method");
}

TEST(CalibrationJsonTest, json_rejects_each_missing_key) {
  for (const std::string key : {"format", "version", "method", "offset_counts", "matrix"}) {
    // GIVEN the valid text with the key renamed WHEN parsed THEN the key is named
    std::string text = kValidJson;
    text.replace(text.find("\"" + key + "\""), key.size() + 2, "\"x" + key + "\"");
    expect_parse_error(text, "missing key \"" + key + "\"");
  }
}

TEST(CalibrationJsonTest, json_rejects_wrong_array_sizes_and_non_numbers) {
  expect_parse_error(replaced("[1.5, -2.25, 3.0]", "[1.5, -2.25]"),
                     "offset_counts has 2 elements, expected 3");
  expect_parse_error(replaced("[1.5, -2.25, 3.0]", "{}"), "offset_counts is not an array");
  expect_parse_error(replaced("[1.5, -2.25, 3.0]", "[1.5, null, 3.0]"),
                     "offset_counts[1] is not a number");
  expect_parse_error(replaced(", [0.0, 0.2, 76.8]]", "]"), "matrix has 2 rows, expected 3");
  expect_parse_error(replaced("[0.1, 77.0, 0.2]", "[0.1, 77.0, 0.2, 0.0]"),
                     "matrix[1] has 4 elements, expected 3");
  expect_parse_error(replaced("[0.1, 77.0, 0.2]", "[0.1, \"77\", 0.2]"),
                     "matrix[1][1] is not a number");
  expect_parse_error(replaced("[[76.9, 0.1, 0.0], [0.1, 77.0, 0.2], [0.0, 0.2, 76.8]]", "7"),
                     "matrix is not an array");
}

TEST(CalibrationJsonTest, json_rejects_non_finite_number) {
  // GIVEN a number too large for a double (JSON has no NaN or infinity literals)
  std::string text = kValidJson;
  text.replace(text.find("76.8"), 4, "1e400");
  // WHEN parsed THEN rejected, naming the overflow
  expect_parse_error(text, "number overflow parsing '1e400'");
  // AND a non-finite calibration (written as null) does not come back as a number
  MagCalibration calibration;
  calibration.matrix(2, 2) = std::numeric_limits<double>::quiet_NaN();
  expect_parse_error(to_json(calibration), "matrix[2][2] is not a number");
}

}  // namespace
}  // namespace mwd::common
