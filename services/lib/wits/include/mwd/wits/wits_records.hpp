#pragma once
// The WITS records the gateway sends: a survey record (WITS record 7, "Survey / Directional")
// for each survey station, a live toolface record for the newest attitude, and a heartbeat.
// Which item carries which value is a map, so a site whose receiver expects other items
// changes the config, not the code; an item mapped to nothing is not sent.
//
// A value that is not known (NaN: no depth yet, an undefined azimuth at vertical) is left out of
// the record, never sent as a number.
//
// What can fail: the builders fail (kInvalidArgument) when no mapped item has a value, and on
// what the encoder refuses (wits0.hpp).

#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "mwd/core/status.hpp"
#include "mwd/wits/wits0.hpp"

namespace mwd::wits {

struct ItemMap {
  // Survey (record 7, the numbers of the WITS predefined record table).
  std::optional<ItemId> survey_measured_depth{ItemId{7, 8}};
  std::optional<ItemId> survey_vertical_depth{ItemId{7, 9}};
  std::optional<ItemId> survey_inclination{ItemId{7, 13}};
  std::optional<ItemId> survey_azimuth{ItemId{7, 15}};  // corrected (true or grid)
  std::optional<ItemId> survey_magnetic_toolface{ItemId{7, 16}};
  std::optional<ItemId> survey_gravity_toolface{ItemId{7, 17}};
  std::optional<ItemId> survey_north{ItemId{7, 18}};
  std::optional<ItemId> survey_east{ItemId{7, 19}};
  std::optional<ItemId> survey_dogleg_severity{ItemId{7, 20}};
  // Live toolface: of the kind the solver reports (gravity above the switch, magnetic below).
  std::optional<ItemId> live_gravity_toolface{ItemId{7, 17}};
  std::optional<ItemId> live_magnetic_toolface{ItemId{7, 16}};
  // The heartbeat: one text item, so a receiver sees the link alive between surveys.
  std::optional<ItemId> heartbeat{ItemId{1, 1}};  // 0101 Well Identifier
};

inline constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

struct SurveyValues {
  double measured_depth = kUnknown;  // in the record's length unit (m or ft)
  double vertical_depth = kUnknown;
  double inclination_deg = kUnknown;
  double azimuth_deg = kUnknown;
  double magnetic_toolface_deg = kUnknown;
  double gravity_toolface_deg = kUnknown;
  double north = kUnknown;
  double east = kUnknown;
  double dogleg_severity = kUnknown;  // deg per 30 m or per 100 ft
};

struct RecordFormat {
  int decimals = 2;
};

core::Result<std::string> survey_record(const SurveyValues& values, const ItemMap& map,
                                        const RecordFormat& format = {});
// toolface_kind: 0 gravity, 1 magnetic (AttitudeMsg::toolface_kind).
core::Result<std::string> live_toolface_record(double toolface_deg, std::uint8_t toolface_kind,
                                               const ItemMap& map, const RecordFormat& format = {});
core::Result<std::string> heartbeat_record(const ItemMap& map, const std::string& well_id);

}  // namespace mwd::wits
