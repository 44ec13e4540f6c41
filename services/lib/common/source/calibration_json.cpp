#include "mwd/common/calibration_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

namespace mwd::common {
namespace {

core::Status parse_error(std::string message) {
  return {core::StatusCode::kParseError, "mag calibration: " + std::move(message)};
}

core::Result<Eigen::Vector3d> vector3_from_json(const nlohmann::json& value,
                                                const std::string& what) {
  if (!value.is_array()) return parse_error(what + " is not an array");
  if (value.size() != 3) {
    return parse_error(what + " has " + std::to_string(value.size()) + " elements, expected 3");
  }
  Eigen::Vector3d out;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& element = value[i];
    const std::string where = what + "[" + std::to_string(i) + "]";
    if (!element.is_number()) return parse_error(where + " is not a number");
    out(static_cast<Eigen::Index>(i)) = element.get<double>();
    if (!std::isfinite(out(static_cast<Eigen::Index>(i)))) {
      return parse_error(where + " is not a finite number");
    }
  }
  return out;
}

}  // namespace

std::string to_json(const core::MagCalibration& calibration) {
  nlohmann::json matrix = nlohmann::json::array();
  for (Eigen::Index r = 0; r < 3; ++r) {
    matrix.push_back(
        {calibration.matrix(r, 0), calibration.matrix(r, 1), calibration.matrix(r, 2)});
  }
  const nlohmann::json j = {
      {"format", kMagCalibrationFormat},
      {"version", kMagCalibrationVersion},
      {"method", calibration.method},
      {"offset_counts",
       {calibration.offset_counts.x(), calibration.offset_counts.y(),
        calibration.offset_counts.z()}},
      {"matrix", std::move(matrix)},
  };
  // Replace, not throw, on invalid UTF-8 in the method name.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

core::Result<core::MagCalibration> mag_calibration_from_json(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return parse_error(std::string("invalid JSON: ") + e.what());
  }
  try {
    if (!j.is_object()) return parse_error("not a JSON object");
    for (const char* key : {"format", "version", "method", "offset_counts", "matrix"}) {
      if (!j.contains(key)) return parse_error(std::string("missing key \"") + key + "\"");
    }
    if (!j["format"].is_string() || j["format"].get<std::string>() != kMagCalibrationFormat) {
      return parse_error("format is " + j["format"].dump() + ", expected \"" +
                         kMagCalibrationFormat + "\"");
    }
    if (!j["version"].is_number_integer() ||
        j["version"].get<long long>() != kMagCalibrationVersion) {
      return parse_error("unsupported version " + j["version"].dump() + ", expected " +
                         std::to_string(kMagCalibrationVersion));
    }
    if (!j["method"].is_string() || j["method"].get<std::string>().empty()) {
      return parse_error("method is not a non-empty string");
    }

    core::MagCalibration calibration;
    calibration.method = j["method"].get<std::string>();
    auto offset = vector3_from_json(j["offset_counts"], "offset_counts");
    if (!offset.ok()) return offset.status();
    calibration.offset_counts = *offset;

    const auto& matrix = j["matrix"];
    if (!matrix.is_array()) return parse_error("matrix is not an array");
    if (matrix.size() != 3) {
      return parse_error("matrix has " + std::to_string(matrix.size()) + " rows, expected 3");
    }
    for (std::size_t r = 0; r < 3; ++r) {
      auto row = vector3_from_json(matrix[r], "matrix[" + std::to_string(r) + "]");
      if (!row.ok()) return row.status();
      calibration.matrix.row(static_cast<Eigen::Index>(r)) = row->transpose();
    }
    return calibration;
  } catch (const nlohmann::json::exception& e) {
    // Every access above is type-checked first; this is a backstop, not a path.
    return parse_error(e.what());
  }
}

}  // namespace mwd::common
