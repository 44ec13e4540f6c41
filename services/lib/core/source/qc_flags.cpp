#include "mwd/core/qc_flags.hpp"

#include <array>
#include <utility>

namespace mwd::core {
namespace {

constexpr std::array<std::pair<std::uint32_t, std::string_view>, 13> kQcNames{{
    {kQcNonFinite, "non_finite"},
    {kQcInclinometerInconsistent, "inclinometer_inconsistent"},
    {kQcInclinometerAlarm, "inclinometer_alarm"},
    {kQcGravityOutOfRange, "gravity_out_of_range"},
    {kQcMagnetometerSaturated, "magnetometer_saturated"},
    {kQcFieldMissing, "field_missing"},
    {kQcTotalFieldOutOfTolerance, "total_field_out_of_tolerance"},
    {kQcDipOutOfTolerance, "dip_out_of_tolerance"},
    {kQcAzimuthUndefined, "azimuth_undefined"},
    {kQcGravityToolfaceUndefined, "gravity_toolface_undefined"},
    {kQcMagneticToolfaceUndefined, "magnetic_toolface_undefined"},
    {kQcHemisphereAmbiguous, "hemisphere_ambiguous"},
    {kQcReferenceUnavailable, "reference_unavailable"},
}};

}  // namespace

std::string qc_to_string(std::uint32_t flags) {
  if (flags == kQcOk) return "ok";
  std::string text;
  for (const auto& [bit, name] : kQcNames) {
    if ((flags & bit) == 0) continue;
    if (!text.empty()) text += '|';
    text += name;
    flags &= ~bit;
  }
  if (flags != 0) {  // bits without a name: keep them visible rather than drop them
    if (!text.empty()) text += '|';
    text += "unknown_" + std::to_string(flags);
  }
  return text;
}

Result<std::uint32_t> qc_from_string(std::string_view text) {
  if (text == "ok") return std::uint32_t{kQcOk};
  std::uint32_t flags = kQcOk;
  while (!text.empty()) {
    const std::size_t bar = text.find('|');
    const std::string_view name = text.substr(0, bar);
    bool found = false;
    for (const auto& [bit, known] : kQcNames) {
      if (known == name) {
        flags |= bit;
        found = true;
        break;
      }
    }
    if (!found) {
      return Status{StatusCode::kParseError, "unknown QC flag '" + std::string(name) + "'"};
    }
    text = bar == std::string_view::npos ? std::string_view{} : text.substr(bar + 1);
  }
  return flags;
}

}  // namespace mwd::core
