#pragma once
// The rig's messages as JSON objects, field names as in the IDL (idl/mwd/*.idl), so the `json`
// Foxglove channels and the page read the same names. An undefined value (NaN) is null.
// Nothing here fails.

#include <nlohmann/json.hpp>

#include "mwd/transport/messages.hpp"

namespace mwd::dashboard {

nlohmann::json to_json(const transport::RawSampleMsg& msg);
nlohmann::json to_json(const transport::AttitudeMsg& msg);
nlohmann::json to_json(const transport::MagCalibrationMsg& msg);
nlohmann::json to_json(const transport::SurveyStationMsg& msg);
nlohmann::json to_json(const transport::ServiceHealthMsg& msg);
nlohmann::json to_json(const transport::RigDepthMsg& msg);

// A JSON schema (draft 2020-12) of the JSON form of a rig topic's type; null for an unknown topic.
nlohmann::json json_schema_for_topic(const std::string& topic);

}  // namespace mwd::dashboard
