// The one place where message structs meet the generated IDL types. A field added to
// messages.hpp or idl/mwd/*.idl must be added here, and to the round-trip test.
#include "mwd/transport/idl_convert.hpp"

#include <string>

namespace mwd::transport::fastdds {
namespace {

base::Status to_idl_enum(GravitySensor in, idl::GravitySensor& out) {
  switch (in) {
    case GravitySensor::kInclinometer:
      out = idl::GRAVITY_SENSOR_INCLINOMETER;
      return {};
    case GravitySensor::kAccelerometer:
      out = idl::GRAVITY_SENSOR_ACCELEROMETER;
      return {};
  }
  return {base::StatusCode::kInvalidArgument,
          "gravity_sensor " + std::to_string(static_cast<int>(in)) + " is not a GravitySensor"};
}

base::Status from_idl_enum(idl::GravitySensor in, GravitySensor& out) {
  switch (in) {
    case idl::GRAVITY_SENSOR_INCLINOMETER:
      out = GravitySensor::kInclinometer;
      return {};
    case idl::GRAVITY_SENSOR_ACCELEROMETER:
      out = GravitySensor::kAccelerometer;
      return {};
  }
  // A foreign writer may send any 32-bit value here.
  return {
      base::StatusCode::kInvalidArgument,
      "gravity_sensor " + std::to_string(static_cast<long long>(in)) + " is not a GravitySensor"};
}

}  // namespace

base::Status to_idl(const RawSampleMsg& in, idl::RawSample& out) {
  idl::GravitySensor sensor{};
  if (auto status = to_idl_enum(in.gravity_sensor, sensor); !status.ok()) return status;
  out.tool_id(in.tool_id);
  out.seq(in.sequence);
  out.t_sample_ns(in.t_sample_ns);
  out.gravity_sensor(sensor);
  out.alpha_x_deg(in.alpha_x_deg);
  out.alpha_y_deg(in.alpha_y_deg);
  out.inclinometer_status(in.inclinometer_status);
  out.accel_g(in.accel_g);
  out.mag_counts(in.mag_counts);
  out.mag_counts_per_gauss(in.mag_counts_per_gauss);
  out.magnetometer_status(in.magnetometer_status);
  out.temperature_c(in.temperature_c);
  return {};
}

base::Status from_idl(const idl::RawSample& in, RawSampleMsg& out) {
  if (auto status = from_idl_enum(in.gravity_sensor(), out.gravity_sensor); !status.ok()) {
    return status;
  }
  out.tool_id = in.tool_id();
  out.sequence = in.seq();
  out.t_sample_ns = in.t_sample_ns();
  out.alpha_x_deg = in.alpha_x_deg();
  out.alpha_y_deg = in.alpha_y_deg();
  out.inclinometer_status = in.inclinometer_status();
  out.accel_g = in.accel_g();
  out.mag_counts = in.mag_counts();
  out.mag_counts_per_gauss = in.mag_counts_per_gauss();
  out.magnetometer_status = in.magnetometer_status();
  out.temperature_c = in.temperature_c();
  return {};
}

base::Status to_idl(const AttitudeMsg& in, idl::Attitude& out) {
  out.tool_id(in.tool_id);
  out.seq(in.sequence);
  out.t_sample_ns(in.t_sample_ns);
  out.inclination_deg(in.inclination_deg);
  out.azimuth_magnetic_deg(in.azimuth_magnetic_deg);
  out.azimuth_true_deg(in.azimuth_true_deg);
  out.azimuth_grid_deg(in.azimuth_grid_deg);
  out.toolface_deg(in.toolface_deg);
  out.toolface_kind(in.toolface_kind);
  out.gravity_toolface_deg(in.gravity_toolface_deg);
  out.magnetic_toolface_deg(in.magnetic_toolface_deg);
  out.total_field_nT(in.total_field_nT);
  out.total_gravity_g(in.total_gravity_g);
  out.dip_deg(in.dip_deg);
  out.qc(in.qc);
  out.model(in.model);
  out.reference_source(in.reference_source);
  return {};
}

base::Status from_idl(const idl::Attitude& in, AttitudeMsg& out) {
  out.tool_id = in.tool_id();
  out.sequence = in.seq();
  out.t_sample_ns = in.t_sample_ns();
  out.inclination_deg = in.inclination_deg();
  out.azimuth_magnetic_deg = in.azimuth_magnetic_deg();
  out.azimuth_true_deg = in.azimuth_true_deg();
  out.azimuth_grid_deg = in.azimuth_grid_deg();
  out.toolface_deg = in.toolface_deg();
  out.toolface_kind = in.toolface_kind();
  out.gravity_toolface_deg = in.gravity_toolface_deg();
  out.magnetic_toolface_deg = in.magnetic_toolface_deg();
  out.total_field_nT = in.total_field_nT();
  out.total_gravity_g = in.total_gravity_g();
  out.dip_deg = in.dip_deg();
  out.qc = in.qc();
  out.model = in.model();
  out.reference_source = in.reference_source();
  return {};
}

base::Status to_idl(const MagCalibrationMsg& in, idl::MagCalibration& out) {
  out.tool_id(in.tool_id);
  out.offset_counts(in.offset_counts);
  out.matrix(in.matrix);
  out.method(in.method);
  out.t_created_ns(in.t_created_ns);
  return {};
}

base::Status from_idl(const idl::MagCalibration& in, MagCalibrationMsg& out) {
  out.tool_id = in.tool_id();
  out.offset_counts = in.offset_counts();
  out.matrix = in.matrix();
  out.method = in.method();
  out.t_created_ns = in.t_created_ns();
  return {};
}

base::Status to_idl(const SurveyStationMsg& in, idl::SurveyStation& out) {
  out.tool_id(in.tool_id);
  out.t_first_ns(in.t_first_ns);
  out.t_last_ns(in.t_last_ns);
  out.sample_count(in.sample_count);
  if (auto status = to_idl(in.attitude, out.averaged_attitude()); !status.ok()) return status;
  out.inclination_spread_deg(in.inclination_spread_deg);
  out.azimuth_spread_deg(in.azimuth_spread_deg);
  out.toolface_spread_deg(in.toolface_spread_deg);
  out.measured_depth_m(in.measured_depth_m);
  return {};
}

base::Status from_idl(const idl::SurveyStation& in, SurveyStationMsg& out) {
  out.tool_id = in.tool_id();
  out.t_first_ns = in.t_first_ns();
  out.t_last_ns = in.t_last_ns();
  out.sample_count = in.sample_count();
  if (auto status = from_idl(in.averaged_attitude(), out.attitude); !status.ok()) return status;
  out.inclination_spread_deg = in.inclination_spread_deg();
  out.azimuth_spread_deg = in.azimuth_spread_deg();
  out.toolface_spread_deg = in.toolface_spread_deg();
  out.measured_depth_m = in.measured_depth_m();
  return {};
}

base::Status to_idl(const RigDepthMsg& in, idl::RigDepth& out) {
  out.well_id(in.well_id);
  out.t_ns(in.t_ns);
  out.bit_depth_m(in.bit_depth_m);
  out.hole_depth_m(in.hole_depth_m);
  out.source(in.source);
  return {};
}

base::Status from_idl(const idl::RigDepth& in, RigDepthMsg& out) {
  out.well_id = in.well_id();
  out.t_ns = in.t_ns();
  out.bit_depth_m = in.bit_depth_m();
  out.hole_depth_m = in.hole_depth_m();
  out.source = in.source();
  return {};
}

base::Status to_idl(const ServiceHealthMsg& in, idl::ServiceHealth& out) {
  out.service(in.service);
  out.t_report_ns(in.t_report_ns);
  out.samples_received(in.samples_received);
  out.samples_rejected(in.samples_rejected);
  out.solutions_published(in.solutions_published);
  out.qc_flagged(in.qc_flagged);
  out.unknown_tools(in.unknown_tools);
  out.detail(in.detail);
  return {};
}

base::Status from_idl(const idl::ServiceHealth& in, ServiceHealthMsg& out) {
  out.service = in.service();
  out.t_report_ns = in.t_report_ns();
  out.samples_received = in.samples_received();
  out.samples_rejected = in.samples_rejected();
  out.solutions_published = in.solutions_published();
  out.qc_flagged = in.qc_flagged();
  out.unknown_tools = in.unknown_tools();
  out.detail = in.detail();
  return {};
}

}  // namespace mwd::transport::fastdds
