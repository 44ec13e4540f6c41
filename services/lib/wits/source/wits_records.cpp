#include "mwd/wits/wits_records.hpp"

#include <cmath>
#include <vector>

namespace mwd::wits {
namespace {

// Adds the item when it is mapped and the value known.
core::Status add(std::vector<Item>& items, const std::optional<ItemId>& id, double value,
                 int decimals) {
  if (!id || !std::isfinite(value)) return {};
  auto item = numeric_item(*id, value, decimals);
  if (!item.ok()) return item.status();
  items.push_back(std::move(item).value());
  return {};
}

}  // namespace

core::Result<std::string> survey_record(const SurveyValues& v, const ItemMap& map,
                                        const RecordFormat& format) {
  std::vector<Item> items;
  const int d = format.decimals;
  for (core::Status st :
       {add(items, map.survey_measured_depth, v.measured_depth, d),
        add(items, map.survey_vertical_depth, v.vertical_depth, d),
        add(items, map.survey_inclination, v.inclination_deg, d),
        add(items, map.survey_azimuth, v.azimuth_deg, d),
        add(items, map.survey_magnetic_toolface, v.magnetic_toolface_deg, d),
        add(items, map.survey_gravity_toolface, v.gravity_toolface_deg, d),
        add(items, map.survey_north, v.north, d), add(items, map.survey_east, v.east, d),
        add(items, map.survey_dogleg_severity, v.dogleg_severity, d)}) {
    if (!st.ok()) return st;
  }
  if (items.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "WITS: the survey has no value for any mapped item"};
  }
  return encode_record(items);
}

core::Result<std::string> live_toolface_record(double toolface_deg, std::uint8_t toolface_kind,
                                               const ItemMap& map, const RecordFormat& format) {
  std::vector<Item> items;
  const auto& id = toolface_kind == 1 ? map.live_magnetic_toolface : map.live_gravity_toolface;
  if (core::Status st = add(items, id, toolface_deg, format.decimals); !st.ok()) return st;
  if (items.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument,
                        "WITS: no live toolface to send (undefined, or its item not mapped)"};
  }
  return encode_record(items);
}

core::Result<std::string> heartbeat_record(const ItemMap& map, const std::string& well_id) {
  if (!map.heartbeat) {
    return core::Status{core::StatusCode::kInvalidArgument, "WITS: no heartbeat item mapped"};
  }
  auto item = text_item(*map.heartbeat, well_id);
  if (!item.ok()) return item.status();
  return encode_record({item.value()});
}

}  // namespace mwd::wits
