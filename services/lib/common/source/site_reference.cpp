#include "mwd/common/site_reference.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "mwd/common/geomagnetic_model.hpp"
#include "mwd/core/qc_flags.hpp"

namespace mwd::common {
namespace {

using core::Status;
using core::StatusCode;

constexpr std::int64_t kNsPerDay = 86'400'000'000'000LL;

Status invalid(const std::string& message) {
  return {StatusCode::kInvalidArgument, message};
}

// "2025.00-2030.00" style, as the model's window reads in messages.
std::string window_of(const core::GeomagneticCoefficients& c) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f to %.2f", c.valid_from_year, c.valid_until_year);
  return text;
}

}  // namespace

std::int64_t utc_day_of(std::int64_t unix_ns) {
  std::int64_t day = unix_ns / kNsPerDay;
  if (unix_ns % kNsPerDay < 0) --day;  // floor: a time before 1970 is on the day before
  return day;
}

core::Result<SiteReference> SiteReference::create(const TypedReference& typed,
                                                  const std::optional<ReferenceSite>& site) {
  SiteReference reference;
  reference.typed_ = typed;
  if (!site) return reference;
  auto model = builtin_geomagnetic_model(site->model);
  if (!model.ok()) return invalid("reference.model: " + model.status().message());
  if (!site->latitude_deg || !site->longitude_deg) {
    return invalid("reference.model " + site->model +
                   " needs the site's latitude_deg and longitude_deg");
  }
  if (!(std::isfinite(*site->latitude_deg) && std::abs(*site->latitude_deg) <= 90.0)) {
    return invalid("reference.latitude_deg must be in [-90, 90]");
  }
  if (!(std::isfinite(*site->longitude_deg) && *site->longitude_deg >= -180.0 &&
        *site->longitude_deg <= 360.0)) {
    return invalid("reference.longitude_deg must be in [-180, 360] (east positive)");
  }
  // The evaluator's own range: from below the surface (a deep well) to near space.
  if (!(std::isfinite(site->height_m) && site->height_m >= -10'000.0 &&
        site->height_m <= 1'000'000.0)) {
    return invalid("reference.height_m must be in [-10000, 1000000] m above the ellipsoid");
  }
  if (typed.field.total_field_nT && typed.field.dip_deg && typed.declination_typed) {
    return invalid("reference.model " + site->model +
                   " gives nothing: total_field_nT, dip_deg and declination_deg are all typed "
                   "(remove the values the model is to give)");
  }
  reference.site_ = site;
  reference.coefficients_ = std::move(model).value();
  return reference;
}

DayReference SiteReference::for_day(std::int64_t utc_day) const {
  return at_year(core::decimal_year_from_unix_ns(utc_day * kNsPerDay));
}

DayReference SiteReference::at_year(double decimal_year) const {
  DayReference day;
  day.field = typed_.field;
  if (!coefficients_) {
    day.source = "typed";
    return day;
  }
  day.declination_from_model = !typed_.declination_typed;
  const core::GeodeticPosition position{*site_->latitude_deg, *site_->longitude_deg,
                                        site_->height_m / 1000.0};
  const auto field = core::evaluate_geomagnetic_field(*coefficients_, position, decimal_year);
  if (!field.ok()) {
    // Outside the window: the values the model was to give stay absent.
    day.unavailable = true;
    day.source = "none";
    return day;
  }
  day.source = site_->model;
  if (!typed_.field.total_field_nT) day.field.total_field_nT = field->total_nT;
  if (!typed_.field.dip_deg) day.field.dip_deg = field->inclination_deg;
  if (!typed_.declination_typed) day.field.declination_deg = field->declination_deg;
  return day;
}

core::Status SiteReference::check_valid_at(std::int64_t unix_ns) const {
  return check_valid_at_year(core::decimal_year_from_unix_ns(utc_day_of(unix_ns) * kNsPerDay));
}

core::Status SiteReference::check_valid_at_year(double year) const {
  if (!coefficients_) return {};
  if (std::isfinite(year) && year >= coefficients_->valid_from_year &&
      year <= coefficients_->valid_until_year) {
    return {};
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", year);
  return invalid("reference.model " + site_->model + " is valid from " + window_of(*coefficients_) +
                 ", not at " + text + ": choose a model valid at that date");
}

std::string SiteReference::describe() const {
  if (!coefficients_) return "typed";
  char text[160];
  std::snprintf(text, sizeof text, "%s@%.4f,%.4f,%.0fm:", site_->model.c_str(),
                *site_->latitude_deg, *site_->longitude_deg, site_->height_m);
  std::string line = text;
  bool first = true;
  for (const auto& [name, typed] :
       {std::pair<const char*, bool>{"F", typed_.field.total_field_nT.has_value()},
        std::pair<const char*, bool>{"I", typed_.field.dip_deg.has_value()},
        std::pair<const char*, bool>{"D", typed_.declination_typed}}) {
    if (typed) continue;
    if (!first) line += ',';
    line += name;
    first = false;
  }
  return line;
}

const DayReference& DailyReference::at(const SiteReference& reference, std::int64_t t_sample_ns) {
  const std::int64_t day = utc_day_of(t_sample_ns);
  if (!day_ || *day_ != day) {
    value_ = reference.for_day(day);
    day_ = day;
    ++evaluations_;
  }
  return value_;
}

core::SolverConfig with_reference(const core::SolverConfig& config, const DayReference& day) {
  core::SolverConfig solved = config;
  solved.reference = day.field;
  return solved;
}

void apply_site_reference(core::AttitudeSolution& solution, const DayReference& day) {
  if (!day.unavailable) return;
  solution.qc |= core::kQcReferenceUnavailable;
  if (day.declination_from_model) {
    solution.azimuth_true_deg.reset();
    solution.azimuth_grid_deg.reset();
  }
}

}  // namespace mwd::common
