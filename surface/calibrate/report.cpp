#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mwd/common/calibration_json.hpp"

namespace mwd::calibrate {
namespace {

std::string fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string vec(const Eigen::Vector3d& v, int decimals) {
  return fixed(v.x(), decimals) + "  " + fixed(v.y(), decimals) + "  " + fixed(v.z(), decimals);
}

nlohmann::json json_vector(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

std::string report_text(const CalibrationReport& r) {
  std::ostringstream out;
  out << method_name(r.method) << " calibration";
  if (!r.tool_id.empty()) out << " of tool " << r.tool_id;
  out << " from " << r.source << ": " << (r.ok ? "done" : "REFUSED") << "\n";
  if (!r.ok) out << "  reason             " << r.refusal << "\n";
  out << "  samples            " << r.sample_count;
  if (r.samples_rejected > 0) out << " (" << r.samples_rejected << " rejected)";
  out << "\n";
  if (r.coverage) {
    out << "  coverage           " << fixed(r.coverage->coverage * 100.0, 0) << "% ("
        << r.coverage->sectors_covered << "/" << kSectorCount << " orientation sectors)";
    if (!r.coverage->missing.empty() && r.coverage->sectors_covered > 0) {
      out << "; not seen:";
      for (const auto& label : r.coverage->missing) out << " " << label;
    }
    out << "\n";
  }
  if (r.ellipsoid) {
    out << "  residual RMS       " << fixed(r.ellipsoid->residual_rms_nT, 1) << " nT\n";
    out << "  field              " << fixed(r.ellipsoid->field_nT, 0) << " nT";
    if (r.reference_field_nT) {
      out << " (the reference)";
      if (r.field_from_gain_nT) {
        const double diff = *r.field_from_gain_nT - *r.reference_field_nT;
        out << "; from the sensor gain " << fixed(*r.field_from_gain_nT, 0) << " nT ("
            << (diff >= 0 ? "+" : "") << fixed(diff, 0) << " nT, " << (diff >= 0 ? "+" : "")
            << fixed(100.0 * diff / *r.reference_field_nT, 2) << "%)";
      }
    } else {
      out << " (from the sensor gain, " << fixed(r.counts_per_gauss, 0) << " counts/gauss)";
    }
    out << "\n";
  }
  if (r.steps) {
    for (std::size_t i = 0; i < kTurntableStepCount; ++i) {
      const StepReading& s = (*r.steps)[i];
      out << "  " << kTurntableSteps[i]
          << std::string(19 - std::string(kTurntableSteps[i]).size(), ' ') << vec(s.mean_counts, 1)
          << " counts (sd " << vec(s.sd_counts, 1) << ", " << s.count << " samples)\n";
    }
  }
  if (r.extremes) {
    const auto& e = *r.extremes;
    out << "  half-ranges        " << fixed(0.5 * (e.x_max - e.x_min), 1) << "  "
        << fixed(0.5 * (e.y_max - e.y_min), 1) << "  " << fixed(0.5 * (e.z_max - e.z_min), 1)
        << " counts\n";
    if (r.horizontal_field_nT) {
      out << "  horizontal field   " << fixed(*r.horizontal_field_nT, 0)
          << " nT (reference total * cos dip)\n";
    } else {
      out << "  scale              axes normalised to x at " << fixed(r.counts_per_gauss, 0)
          << " counts/gauss (no reference field)\n";
    }
  }
  if (r.calibration) {
    const auto& c = *r.calibration;
    out << "  offset (counts)    " << vec(c.offset_counts, 3) << "\n";
    for (int row = 0; row < 3; ++row) {
      out << (row == 0 ? "  matrix (nT/count)  " : "                     ")
          << vec(c.matrix.row(row).transpose(), 5) << "\n";
    }
  }
  for (const auto& w : r.warnings) out << "  warning            " << w << "\n";
  if (!r.output_path.empty()) out << "  saved to           " << r.output_path << "\n";
  if (r.published) out << "  published          on the calibration topic\n";
  return out.str();
}

std::string report_json(const CalibrationReport& r) {
  nlohmann::json j;
  j["tool_id"] = r.tool_id.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.tool_id);
  j["method"] = method_name(r.method);
  j["source"] = r.source;
  j["result"] = r.ok ? "ok" : "refused";
  j["reason"] = r.ok ? nlohmann::json(nullptr) : nlohmann::json(r.refusal);
  j["sample_count"] = r.sample_count;
  j["samples_rejected"] = r.samples_rejected;
  j["warnings"] = r.warnings;
  j["counts_per_gauss"] = r.counts_per_gauss;
  if (r.coverage) {
    j["coverage_pct"] = r.coverage->coverage * 100.0;
    j["sectors_covered"] = r.coverage->sectors_covered;
    j["sectors_missing"] = r.coverage->missing;
  }
  if (r.method == Method::kEllipsoid) {
    j["residual_rms_nT"] = r.ellipsoid ? nlohmann::json(r.ellipsoid->residual_rms_nT) : nullptr;
    j["field_nT"] = r.ellipsoid ? nlohmann::json(r.ellipsoid->field_nT) : nullptr;
    j["field_from_gain_nT"] = optional_number(r.field_from_gain_nT);
    j["reference_field_nT"] = optional_number(r.reference_field_nT);
  }
  if (r.steps) {
    nlohmann::json steps = nlohmann::json::object();
    for (std::size_t i = 0; i < kTurntableStepCount; ++i) {
      const StepReading& s = (*r.steps)[i];
      steps[kTurntableSteps[i]] = {{"mean_counts", json_vector(s.mean_counts)},
                                   {"sd_counts", json_vector(s.sd_counts)},
                                   {"samples", s.count}};
    }
    j["steps"] = std::move(steps);
  }
  if (r.extremes) {
    const auto& e = *r.extremes;
    j["extremes_counts"] = {{"x_max", e.x_max}, {"x_min", e.x_min}, {"y_max", e.y_max},
                            {"y_min", e.y_min}, {"z_max", e.z_max}, {"z_min", e.z_min}};
    j["horizontal_field_nT"] = optional_number(r.horizontal_field_nT);
  }
  j["calibration"] = r.calibration ? nlohmann::json::parse(common::to_json(*r.calibration))
                                   : nlohmann::json(nullptr);
  j["output"] = r.output_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.output_path);
  j["published"] = r.published;
  // Replace, not throw, on invalid UTF-8 in an id or a path.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace mwd::calibrate
