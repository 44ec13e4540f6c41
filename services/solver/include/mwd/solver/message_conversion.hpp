#pragma once
// Between the bus's message structs and the core's plain structs: the only place that knows
// both. Raw counts become nT here (calibration, then mounting), so the core sees tool-frame
// physics only.

#include "mwd/core/attitude_solver.hpp"
#include "mwd/core/axis_mounting.hpp"
#include "mwd/core/mag_calibration.hpp"
#include "mwd/core/survey_station.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::solver {

struct SensorMounting {
  core::AxisMounting inclinometer;  // must keep z as the tool axis
  core::AxisMounting magnetometer;
};

// A raw sample as the solver's input: calibration applied to the counts in the sensor frame,
// then both sensors mounted into the tool frame. A non-finite value stays non-finite, so the
// solver flags it; nothing here fails.
core::SensorReading to_sensor_reading(const transport::RawSampleMsg& sample,
                                      const core::MagCalibration& calibration,
                                      const SensorMounting& mounting);

// A solution as an attitude message for the sample it came from (undefined angles are NaN).
transport::AttitudeMsg to_attitude_msg(const core::AttitudeSolution& solution,
                                       const transport::RawSampleMsg& sample);

transport::SurveyStationMsg to_survey_station_msg(const core::SurveyStation& station,
                                                  const std::string& tool_id);

// Fails (kInvalidArgument) on a non-finite entry or a singular matrix: such a calibration
// would turn every reading into nonsense, so it is refused, not applied.
core::Result<core::MagCalibration> to_mag_calibration(const transport::MagCalibrationMsg& msg);
transport::MagCalibrationMsg to_mag_calibration_msg(const core::MagCalibration& calibration,
                                                    const std::string& tool_id,
                                                    std::int64_t t_created_ns);

// The gravity vector (g) of a solved inclinometer reading, with the sign of Gz the solver
// chose; for an accelerometer reading, its vector. Empty when the inclination is undefined.
std::optional<Eigen::Vector3d> gravity_vector(const core::SensorReading& reading,
                                              const core::AttitudeSolution& solution);

}  // namespace mwd::solver
