#pragma once
// The rig's DDS topics as Fast DDS sees them: topic name, registered type name, the IDL that
// defines the type (self-contained: includes resolved) and the default QoS profile names. A
// recorder stores the IDL as the MCAP schema (encoding "omgidl", schema name = type name).
//
// Nothing here fails; find_fastdds_topic returns nullptr for a topic that is not the rig's.

#include <string>
#include <vector>

namespace mwd::transport {

struct FastDdsTopic {
  std::string topic;           // e.g. "mwd/raw_sample"
  std::string type_name;       // e.g. "mwd::idl::RawSample"
  std::string idl;             // the IDL text defining type_name
  std::string writer_profile;  // e.g. "mwd/raw_sample.writer"
  std::string reader_profile;  // e.g. "mwd/raw_sample.reader"
  bool keyed = true;           // every rig topic is keyed (tool_id, or service for health)
};

// In a fixed order: raw sample, attitude, calibration, survey station, health, rig depth.
const std::vector<FastDdsTopic>& fastdds_topics();

const FastDdsTopic* find_fastdds_topic(const std::string& topic);

// The XML profiles built into the library (deploy/fastdds/mwd_single_host.xml).
const char* embedded_qos_profiles();

}  // namespace mwd::transport
