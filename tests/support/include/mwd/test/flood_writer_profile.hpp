#pragma once
// A Fast DDS writer profile no rig profile has, for tests that flood tool ids: unlimited
// instances, KEEP_ALL, reliable, so that it writes any number of keys and every sample is either
// delivered or acknowledged as irrelevant (a count of them is exact). Load it once per process
// (DomainParticipantFactory::load_XML_profiles_string): Fast DDS refuses a name defined twice.

namespace mwd::test {

inline constexpr const char* kFloodWriterProfileName = "test/raw_sample.flood.writer";

inline constexpr const char* kFloodWriterProfiles = R"(<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="test/raw_sample.flood.writer">
    <topic>
      <historyQos><kind>KEEP_ALL</kind></historyQos>
      <resourceLimitsQos><max_instances>0</max_instances><max_samples_per_instance>0</max_samples_per_instance><max_samples>0</max_samples></resourceLimitsQos>
    </topic>
    <qos>
      <reliability><kind>RELIABLE</kind></reliability>
      <durability><kind>VOLATILE</kind></durability>
    </qos>
  </data_writer>
</profiles></dds>)";

}  // namespace mwd::test
