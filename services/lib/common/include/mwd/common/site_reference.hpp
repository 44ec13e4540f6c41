#pragma once
// The reference field a solver checks and corrects with: values typed in by the operator, or a
// geomagnetic model (a built-in WMM) evaluated at the site's position on each sample's UTC date,
// or both. A typed value overrides the model's, value by value (total field, dip, declination):
// a declination from a local survey beats the model's, while field and dip may still come
// from it. The grid convergence is always typed (a model does not give it).
//
// A sample dated outside the model's validity window gets no reference from it: what the model
// would give is absent (see apply_site_reference), the attitude is flagged
// reference_unavailable, never solved with a guess.

#include <cstdint>
#include <optional>
#include <string>

#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/geomagnetism.hpp"
#include "mwd/core/status.hpp"

namespace mwd::common {

// Where the site is, and which model gives its field.
struct ReferenceSite {
  std::string model = "wmm2025";  // a built-in model: wmm2025 | wmm2020
  std::optional<double> latitude_deg;
  std::optional<double> longitude_deg;
  double height_m = 0.0;  // above the WGS-84 ellipsoid
};

// What the operator typed: total field and dip when set, declination when `declination_typed`.
struct TypedReference {
  core::ReferenceField field;
  bool declination_typed = false;
};

// The reference one UTC day's samples are solved with.
struct DayReference {
  core::ReferenceField field;  // the typed values, the model's for the others
  std::string source;          // "typed", the model's name, or "none" (unavailable)
  bool unavailable = false;    // the model has no value at this date
  bool declination_from_model = false;
};

class SiteReference {
 public:
  // Without a site, every day gets the typed values. With one: fails (kInvalidArgument) on an
  // unknown model, a missing or out-of-range position, or when every value is typed (the model
  // would give nothing).
  static core::Result<SiteReference> create(const TypedReference& typed,
                                            const std::optional<ReferenceSite>& site);

  bool has_model() const { return coefficients_.has_value(); }
  // The reference of the UTC day `utc_day` (days since 1970-01-01): evaluates the model, so
  // callers keep it for the day (DailyReference).
  DayReference for_day(std::int64_t utc_day) const;
  // The same at a decimal year (a date as NOAA's software reckons it).
  DayReference at_year(double decimal_year) const;
  // kInvalidArgument naming the model's window when the model has no value on the UTC day of
  // `unix_ns`, or at `decimal_year`.
  core::Status check_valid_at(std::int64_t unix_ns) const;
  core::Status check_valid_at_year(double decimal_year) const;
  // One token for logs and the health topic: "typed", or the model, the site and the values
  // the model gives (the others typed), e.g. "wmm2025@80.0000,0.0000,0m:F,I,D".
  std::string describe() const;

 private:
  TypedReference typed_;
  std::optional<ReferenceSite> site_;
  std::optional<core::GeomagneticCoefficients> coefficients_;
};

// The UTC day (days since 1970-01-01) of a time in ns since the Unix epoch.
std::int64_t utc_day_of(std::int64_t unix_ns);

// One stream's reference (a tool's samples), evaluated only when a sample's UTC day differs
// from the last one's: the 100 Hz path does not evaluate spherical harmonics per sample.
class DailyReference {
 public:
  const DayReference& at(const SiteReference& reference, std::int64_t t_sample_ns);
  std::uint64_t evaluations() const { return evaluations_; }

 private:
  std::optional<std::int64_t> day_;
  DayReference value_;
  std::uint64_t evaluations_ = 0;
};

// `config` with the day's reference field, to solve with.
core::SolverConfig with_reference(const core::SolverConfig& config, const DayReference& day);
// After solving: an unavailable day flags the solution, and drops the true and grid azimuth
// when the model was to give the declination.
void apply_site_reference(core::AttitudeSolution& solution, const DayReference& day);

}  // namespace mwd::common
