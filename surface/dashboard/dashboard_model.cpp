#include "dashboard_model.hpp"

#include <algorithm>
#include <cmath>

#include "mwd/core/qc_flags.hpp"

namespace mwd::dashboard {
namespace {

using nlohmann::json;

json number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

double age_s(std::int64_t now_ns, std::int64_t then_ns) {
  return static_cast<double>(now_ns - then_ns) / 1e9;
}

double shown_azimuth(const transport::AttitudeMsg& msg, core::survey::NorthKind north) {
  switch (north) {
    case core::survey::NorthKind::kMagnetic:
      return msg.azimuth_magnetic_deg;
    case core::survey::NorthKind::kGrid:
      return msg.azimuth_grid_deg;
    case core::survey::NorthKind::kTrue:
      break;
  }
  return msg.azimuth_true_deg;
}

// Flags that make a station unfit for the trajectory: no valid angles, or a magnetic reading
// that fails the reference field check.
constexpr std::uint32_t kStationRejectMask =
    core::kQcInvalidatingMask | core::kQcMagneticInvalidatingMask |
    core::kQcTotalFieldOutOfTolerance | core::kQcDipOutOfTolerance;

}  // namespace

DashboardModel::DashboardModel(ModelOptions options) : options_(options) {}

void DashboardModel::on_attitude(const transport::AttitudeMsg& msg, std::int64_t now_ns) {
  Tool& tool = tools_[msg.tool_id];
  tool.latest = msg;
  tool.received_ns = now_ns;
  ++tool.received;
  fresh_attitudes_.insert(msg.tool_id);
}

void DashboardModel::on_station(const transport::SurveyStationMsg& msg, std::int64_t now_ns) {
  Tool& tool = tools_[msg.tool_id];
  if (tool.received_ns == 0) {
    // A station before any attitude (a durable topic's history): the tool is known, not live.
    tool.latest.tool_id = msg.tool_id;
  }
  (void)now_ns;
  // A station delivered twice (durable history on a reconnect) is kept once.
  for (const auto& s : tool.stations) {
    if (s.t_first_ns == msg.t_first_ns && s.t_last_ns == msg.t_last_ns) return;
  }
  tool.stations.push_back(msg);
  changed_stations_.insert(msg.tool_id);
}

void DashboardModel::on_depth(const transport::RigDepthMsg& msg, std::int64_t now_ns) {
  depth_ = msg;
  depth_received_ns_ = now_ns;
}

void DashboardModel::on_health(const transport::ServiceHealthMsg& msg, std::int64_t now_ns) {
  health_[msg.service] = Health{msg, now_ns};
}

json DashboardModel::attitude_json(const Tool& tool) const {
  const transport::AttitudeMsg& a = tool.latest;
  return {{"tool", a.tool_id},
          {"seq", a.sequence},
          {"inc", number(a.inclination_deg)},
          {"azi", number(shown_azimuth(a, options_.north))},
          {"tf", number(a.toolface_deg)},
          {"tf_kind", a.toolface_kind == 1 ? "magnetic" : "gravity"},
          {"gtf", number(a.gravity_toolface_deg)},
          {"mtf", number(a.magnetic_toolface_deg)},
          {"field_nT", number(a.total_field_nT)},
          {"dip", number(a.dip_deg)},
          {"g", number(a.total_gravity_g)},
          {"qc", a.qc},
          {"qc_text", core::qc_to_string(a.qc)},
          {"field_ok", (a.qc & (core::kQcTotalFieldOutOfTolerance | core::kQcFieldMissing |
                                core::kQcMagnetometerSaturated)) == 0},
          {"dip_ok", (a.qc & (core::kQcDipOutOfTolerance | core::kQcFieldMissing |
                              core::kQcMagnetometerSaturated)) == 0},
          {"model", a.model}};
}

json DashboardModel::station_rows(const Tool& tool) const {
  // Stations in measured-depth order; one without a depth cannot be placed.
  std::vector<const transport::SurveyStationMsg*> ordered;
  for (const auto& s : tool.stations) ordered.push_back(&s);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) {
    const bool a_ok = std::isfinite(a->measured_depth_m);
    const bool b_ok = std::isfinite(b->measured_depth_m);
    if (a_ok != b_ok) return a_ok;
    return a_ok && a->measured_depth_m < b->measured_depth_m;
  });

  core::survey::TrajectoryOptions trajectory;
  trajectory.vs_azimuth_deg = options_.vs_azimuth_deg;
  trajectory.north.station_north = options_.north;
  trajectory.north.output_north = options_.north;
  auto builder = core::survey::TrajectoryBuilder::create(trajectory);

  json rows = json::array();
  for (const auto* s : ordered) {
    const double azi = shown_azimuth(s->attitude, options_.north);
    json row{{"md", number(s->measured_depth_m)},
             {"inc", number(s->attitude.inclination_deg)},
             {"azi", number(azi)},
             {"qc", core::qc_to_string(s->attitude.qc)},
             {"samples", s->sample_count},
             {"t_last_ns", s->t_last_ns}};
    std::string excluded;
    if (!std::isfinite(s->measured_depth_m)) {
      excluded = "no depth";
    } else if ((s->attitude.qc & kStationRejectMask) != 0) {
      excluded = "QC";
    } else if (!std::isfinite(azi) && s->attitude.inclination_deg > 0.0) {
      excluded = std::string("no ") + core::survey::to_string(options_.north) + " azimuth";
    } else if (!builder.ok()) {
      excluded = builder.status().message();
    } else {
      auto point = builder.value().add(
          {s->measured_depth_m, s->attitude.inclination_deg, std::isfinite(azi) ? azi : 0.0});
      if (!point.ok()) {
        excluded = point.status().message();
      } else {
        row["tvd"] = point->tvd;
        row["n"] = point->north;
        row["e"] = point->east;
        row["dls"] = point->dls;
        row["vs"] = point->vs;
      }
    }
    row["excluded"] = !excluded.empty();
    if (!excluded.empty()) row["reason"] = excluded;
    rows.push_back(std::move(row));
  }
  return rows;
}

json DashboardModel::health_json(std::int64_t now_ns) const {
  json list = json::array();
  for (const auto& [name, h] : health_) {
    const double age = age_s(now_ns, h.received_ns);
    list.push_back({{"service", name},
                    {"alive", age <= options_.health_timeout_s},
                    {"age_s", age},
                    {"received", h.latest.samples_received},
                    {"rejected", h.latest.samples_rejected},
                    {"published", h.latest.solutions_published},
                    {"qc_flagged", h.latest.qc_flagged},
                    {"unknown_tools", h.latest.unknown_tools},
                    {"detail", h.latest.detail}});
  }
  return list;
}

json DashboardModel::config_json() const {
  return {{"north", core::survey::to_string(options_.north)},
          {"vs_azimuth_deg", options_.vs_azimuth_deg}};
}

json DashboardModel::snapshot(std::int64_t now_ns) const {
  json attitudes = json::array();
  json stations = json::object();
  for (const auto& [id, tool] : tools_) {
    if (tool.received_ns != 0) attitudes.push_back(attitude_json(tool));
    stations[id] = station_rows(tool);
  }
  json out = status(now_ns);
  out["type"] = "snapshot";
  out["config"] = config_json();
  out["attitudes"] = std::move(attitudes);
  out["stations"] = std::move(stations);
  return out;
}

std::optional<json> DashboardModel::take_attitudes() {
  if (fresh_attitudes_.empty()) return std::nullopt;
  json items = json::array();
  for (const std::string& id : fresh_attitudes_) items.push_back(attitude_json(tools_.at(id)));
  fresh_attitudes_.clear();
  return json{{"type", "attitudes"}, {"items", std::move(items)}};
}

std::vector<json> DashboardModel::take_station_lists() {
  std::vector<json> out;
  for (const std::string& id : changed_stations_) {
    out.push_back({{"type", "stations"}, {"tool", id}, {"rows", station_rows(tools_.at(id))}});
  }
  changed_stations_.clear();
  return out;
}

json DashboardModel::status(std::int64_t now_ns) const {
  json ages = json::object();
  for (const auto& [id, tool] : tools_) {
    ages[id] = tool.received_ns != 0 ? json(age_s(now_ns, tool.received_ns)) : json(nullptr);
  }
  json depth = nullptr;
  if (depth_) {
    depth = {{"well", depth_->well_id},
             {"bit_m", number(depth_->bit_depth_m)},
             {"hole_m", number(depth_->hole_depth_m)},
             {"source", depth_->source},
             {"age_s", age_s(now_ns, depth_received_ns_)}};
  }
  return {{"type", "status"},
          {"attitude_age_s", std::move(ages)},
          {"depth", std::move(depth)},
          {"health", health_json(now_ns)}};
}

}  // namespace mwd::dashboard
