#include "json_messages.hpp"

#include <cmath>
#include <map>

#include "mwd/transport/message_bus.hpp"

namespace mwd::dashboard {
namespace {

using nlohmann::json;

json number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

template <std::size_t N>
json numbers(const std::array<double, N>& values) {
  json out = json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}

json schema_object(std::map<std::string, std::string> fields) {
  json properties = json::object();
  for (const auto& [name, type] : fields) {
    if (type == "number") {
      properties[name] = {{"type", json::array({"number", "null"})}};
    } else if (type == "number[]") {
      properties[name] = {{"type", "array"},
                          {"items", {{"type", json::array({"number", "null"})}}}};
    } else {
      properties[name] = {{"type", type}};
    }
  }
  return {{"type", "object"}, {"properties", properties}};
}

const std::map<std::string, std::string> kAttitudeFields{{"tool_id", "string"},
                                                         {"seq", "integer"},
                                                         {"t_sample_ns", "integer"},
                                                         {"inclination_deg", "number"},
                                                         {"azimuth_magnetic_deg", "number"},
                                                         {"azimuth_true_deg", "number"},
                                                         {"azimuth_grid_deg", "number"},
                                                         {"toolface_deg", "number"},
                                                         {"toolface_kind", "integer"},
                                                         {"gravity_toolface_deg", "number"},
                                                         {"magnetic_toolface_deg", "number"},
                                                         {"total_field_nT", "number"},
                                                         {"total_gravity_g", "number"},
                                                         {"dip_deg", "number"},
                                                         {"qc", "integer"},
                                                         {"model", "string"},
                                                         {"reference_source", "string"}};

}  // namespace

json to_json(const transport::RawSampleMsg& msg) {
  return {{"tool_id", msg.tool_id},
          {"seq", msg.sequence},
          {"t_sample_ns", msg.t_sample_ns},
          {"gravity_sensor", static_cast<int>(msg.gravity_sensor)},
          {"alpha_x_deg", number(msg.alpha_x_deg)},
          {"alpha_y_deg", number(msg.alpha_y_deg)},
          {"inclinometer_status", msg.inclinometer_status},
          {"accel_g", numbers(msg.accel_g)},
          {"mag_counts", numbers(msg.mag_counts)},
          {"mag_counts_per_gauss", number(msg.mag_counts_per_gauss)},
          {"magnetometer_status", msg.magnetometer_status},
          {"temperature_c", number(msg.temperature_c)}};
}

json to_json(const transport::AttitudeMsg& msg) {
  return {{"tool_id", msg.tool_id},
          {"seq", msg.sequence},
          {"t_sample_ns", msg.t_sample_ns},
          {"inclination_deg", number(msg.inclination_deg)},
          {"azimuth_magnetic_deg", number(msg.azimuth_magnetic_deg)},
          {"azimuth_true_deg", number(msg.azimuth_true_deg)},
          {"azimuth_grid_deg", number(msg.azimuth_grid_deg)},
          {"toolface_deg", number(msg.toolface_deg)},
          {"toolface_kind", msg.toolface_kind},
          {"gravity_toolface_deg", number(msg.gravity_toolface_deg)},
          {"magnetic_toolface_deg", number(msg.magnetic_toolface_deg)},
          {"total_field_nT", number(msg.total_field_nT)},
          {"total_gravity_g", number(msg.total_gravity_g)},
          {"dip_deg", number(msg.dip_deg)},
          {"qc", msg.qc},
          {"model", msg.model},
          {"reference_source", msg.reference_source}};
}

json to_json(const transport::MagCalibrationMsg& msg) {
  return {{"tool_id", msg.tool_id},
          {"offset_counts", numbers(msg.offset_counts)},
          {"matrix", numbers(msg.matrix)},
          {"method", msg.method},
          {"t_created_ns", msg.t_created_ns}};
}

json to_json(const transport::SurveyStationMsg& msg) {
  return {{"tool_id", msg.tool_id},
          {"t_first_ns", msg.t_first_ns},
          {"t_last_ns", msg.t_last_ns},
          {"sample_count", msg.sample_count},
          {"averaged_attitude", to_json(msg.attitude)},
          {"inclination_spread_deg", number(msg.inclination_spread_deg)},
          {"azimuth_spread_deg", number(msg.azimuth_spread_deg)},
          {"toolface_spread_deg", number(msg.toolface_spread_deg)},
          {"measured_depth_m", number(msg.measured_depth_m)}};
}

json to_json(const transport::ServiceHealthMsg& msg) {
  return {{"service", msg.service},
          {"t_report_ns", msg.t_report_ns},
          {"samples_received", msg.samples_received},
          {"samples_rejected", msg.samples_rejected},
          {"solutions_published", msg.solutions_published},
          {"qc_flagged", msg.qc_flagged},
          {"unknown_tools", msg.unknown_tools},
          {"detail", msg.detail}};
}

json to_json(const transport::RigDepthMsg& msg) {
  return {{"well_id", msg.well_id},
          {"t_ns", msg.t_ns},
          {"bit_depth_m", number(msg.bit_depth_m)},
          {"hole_depth_m", number(msg.hole_depth_m)},
          {"source", msg.source}};
}

json json_schema_for_topic(const std::string& topic) {
  const std::string& t = topic;
  if (t == transport::kAttitudeTopic) return schema_object(kAttitudeFields);
  if (t == transport::kRawSampleTopic) {
    return schema_object({{"tool_id", "string"},
                          {"seq", "integer"},
                          {"t_sample_ns", "integer"},
                          {"gravity_sensor", "integer"},
                          {"alpha_x_deg", "number"},
                          {"alpha_y_deg", "number"},
                          {"inclinometer_status", "integer"},
                          {"accel_g", "number[]"},
                          {"mag_counts", "number[]"},
                          {"mag_counts_per_gauss", "number"},
                          {"magnetometer_status", "integer"},
                          {"temperature_c", "number"}});
  }
  if (t == transport::kCalibrationTopic) {
    return schema_object({{"tool_id", "string"},
                          {"offset_counts", "number[]"},
                          {"matrix", "number[]"},
                          {"method", "string"},
                          {"t_created_ns", "integer"}});
  }
  if (t == transport::kSurveyStationTopic) {
    json schema = schema_object({{"tool_id", "string"},
                                 {"t_first_ns", "integer"},
                                 {"t_last_ns", "integer"},
                                 {"sample_count", "integer"},
                                 {"inclination_spread_deg", "number"},
                                 {"azimuth_spread_deg", "number"},
                                 {"toolface_spread_deg", "number"},
                                 {"measured_depth_m", "number"}});
    schema["properties"]["averaged_attitude"] = schema_object(kAttitudeFields);
    return schema;
  }
  if (t == transport::kHealthTopic) {
    return schema_object({{"service", "string"},
                          {"t_report_ns", "integer"},
                          {"samples_received", "integer"},
                          {"samples_rejected", "integer"},
                          {"solutions_published", "integer"},
                          {"qc_flagged", "integer"},
                          {"unknown_tools", "integer"},
                          {"detail", "string"}});
  }
  if (t == transport::kRigDepthTopic) {
    return schema_object({{"well_id", "string"},
                          {"t_ns", "integer"},
                          {"bit_depth_m", "number"},
                          {"hole_depth_m", "number"},
                          {"source", "string"}});
  }
  return nullptr;
}

}  // namespace mwd::dashboard
