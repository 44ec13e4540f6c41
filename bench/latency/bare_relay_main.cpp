// mwd-bare-relay: the floor the pipeline latency is compared with. Subscribes mwd/raw_sample and,
// on Fast DDS's receive thread, republishes each sample on mwd/attitude as an attitude of the
// size the solver publishes (tool id, sequence and sample time copied, the angles filled from
// the raw values, model "exact"), with no conversion to the message structs and no solving.
// Same topics, type names and QoS profiles as the services, so only the work in the middle
// differs from the rig.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "mwd/idl/attitude.h"
#include "mwd/idl/attitudePubSubTypes.h"
#include "mwd/idl/raw_sample.h"
#include "mwd/idl/raw_samplePubSubTypes.h"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/service/bus_options.hpp"
#include "mwd/service/service_app.hpp"
#include "mwd/transport/fastdds_security.hpp"
#include "mwd/transport/fastdds_topics.hpp"
#include "mwd/transport/message_bus.hpp"

namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kService = "mwd-bare-relay";

// Takes every raw sample and writes its attitude-shaped copy at once.
class RelayListener final : public fdds::DataReaderListener {
 public:
  void set_writer(fdds::DataWriter* writer) { writer_ = writer; }

  void on_data_available(fdds::DataReader* reader) override {
    mwd::idl::RawSample in;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&in, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++received_;
      out_.tool_id(in.tool_id());
      out_.seq(in.seq());
      out_.t_sample_ns(in.t_sample_ns());
      out_.inclination_deg(in.alpha_x_deg());
      out_.azimuth_magnetic_deg(in.alpha_y_deg());
      out_.azimuth_true_deg(in.mag_counts()[0]);
      out_.azimuth_grid_deg(in.mag_counts()[1]);
      out_.toolface_deg(in.mag_counts()[2]);
      out_.toolface_kind(0);
      out_.gravity_toolface_deg(in.mag_counts()[2]);
      out_.magnetic_toolface_deg(in.mag_counts()[2]);
      out_.total_field_nT(in.mag_counts_per_gauss());
      out_.total_gravity_g(in.accel_g()[2]);
      out_.dip_deg(in.temperature_c());
      out_.qc(in.inclinometer_status() | in.magnetometer_status());
      out_.model("exact");
      if (writer_ == nullptr || !writer_->write(&out_)) ++write_errors_;
    }
  }

  std::uint64_t received() const { return received_.load(); }
  std::uint64_t write_errors() const { return write_errors_.load(); }

 private:
  fdds::DataWriter* writer_ = nullptr;
  mwd::idl::Attitude out_;  // reused: Fast DDS delivers one sample at a time per reader
  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> write_errors_{0};
};

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp app{
      kService,
      "A bare Fast DDS two-hop relay: mwd/raw_sample in, an attitude of the solver's size out "
      "on mwd/attitude, copied on the receive thread (no solving). The baseline of "
      "mwd-pipeline-latency. Flags override the config file (keys log_level, bus)."};
  service::BusOptions bus_options{app};
  const auto fail = [&app](const std::string& message, int code = service::kExitUsage) {
    return app.fail(code, message);
  };
  runtime::ShutdownSignal& shutdown = app.shutdown();
  if (auto code = app.parse(argc, argv)) return *code;

  const transport::FastDdsBusConfig& bus_config = bus_options.config();
  std::string level = "info";
  const std::string& config_path = app.config_path();
  if (auto s = app.load_config([&](const YAML::Node& root) -> core::Status {
        if (auto st = runtime::reject_unknown_keys(root, {"log_level", "bus"}, config_path);
            !st.ok()) {
          return st;
        }
        return runtime::read_optional(root, "log_level", level, config_path);
      });
      !s.ok()) {
    return fail(s.message());
  }
  auto logger = app.make_logger(level);
  if (!logger.ok()) return fail(logger.status().message());
  auto log = *logger;

  // The same profiles the services use: the file given, else the built-in single-host ones.
  auto factory = fdds::DomainParticipantFactory::get_shared_instance();
  if (bus_config.qos_file.empty()) {
    const std::string xml = transport::embedded_qos_profiles();
    if (factory->load_XML_profiles_string(xml.c_str(), xml.size()) != ReturnCode_t::RETCODE_OK) {
      return fail("Fast DDS cannot parse the built-in profiles", service::kExitFailure);
    }
  } else {
    if (!std::ifstream(bus_config.qos_file).good()) {
      return fail("cannot read Fast DDS profiles file '" + bus_config.qos_file + "'");
    }
    if (factory->load_XML_profiles_file(bus_config.qos_file) != ReturnCode_t::RETCODE_OK) {
      return fail("Fast DDS cannot parse profiles file '" + bus_config.qos_file + "'");
    }
  }
  fdds::DomainParticipantQos participant_qos;
  if (factory->get_participant_qos_from_profile(bus_config.participant_profile, participant_qos) !=
      ReturnCode_t::RETCODE_OK) {
    return fail("no participant profile '" + bus_config.participant_profile + "'");
  }
  participant_qos.name(kService);
  if (auto secured = transport::add_security(bus_config, participant_qos); !secured.ok()) {
    return fail(secured.message(), service::kExitUnavailable);
  }
  fdds::DomainParticipant* participant = factory->create_participant(
      static_cast<fdds::DomainId_t>(bus_config.domain_id), participant_qos);
  if (participant == nullptr) {
    return fail("Fast DDS could not start a participant on domain " +
                    std::to_string(bus_config.domain_id) + transport::security_note(bus_config),
                service::kExitUnavailable);
  }

  // From here on every exit goes through the clean-up below.
  int exit_code = service::kExitOk;
  RelayListener listener;
  fdds::DataReader* reader = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  [&] {
    fdds::TypeSupport raw_type(new idl::RawSamplePubSubType());
    fdds::TypeSupport attitude_type(new idl::AttitudePubSubType());
    if (raw_type.register_type(participant) != ReturnCode_t::RETCODE_OK ||
        attitude_type.register_type(participant) != ReturnCode_t::RETCODE_OK) {
      exit_code = fail("Fast DDS refused the types", service::kExitUnavailable);
      return;
    }
    fdds::Topic* raw_topic = participant->create_topic(
        transport::kRawSampleTopic, raw_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Topic* attitude_topic = participant->create_topic(
        transport::kAttitudeTopic, attitude_type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (raw_topic == nullptr || attitude_topic == nullptr || publisher == nullptr ||
        subscriber == nullptr) {
      exit_code = fail("Fast DDS refused a topic, the publisher or the subscriber",
                       service::kExitUnavailable);
      return;
    }
    const std::string writer_profile = std::string(transport::kAttitudeTopic) + ".writer";
    const std::string reader_profile = std::string(transport::kRawSampleTopic) + ".reader";
    fdds::DataWriterQos writer_qos;
    fdds::DataReaderQos reader_qos;
    if (publisher->get_datawriter_qos_from_profile(writer_profile, writer_qos) !=
            ReturnCode_t::RETCODE_OK ||
        subscriber->get_datareader_qos_from_profile(reader_profile, reader_qos) !=
            ReturnCode_t::RETCODE_OK) {
      exit_code = fail("no profile '" + writer_profile + "' or '" + reader_profile + "'");
      return;
    }
    fdds::DataWriter* writer = publisher->create_datawriter(attitude_topic, writer_qos);
    if (writer == nullptr) {
      exit_code = fail("Fast DDS refused the attitude writer", service::kExitUnavailable);
      return;
    }
    listener.set_writer(writer);
    reader = subscriber->create_datareader(raw_topic, reader_qos, &listener);
    if (reader == nullptr) {
      exit_code = fail("Fast DDS refused the raw sample reader", service::kExitUnavailable);
      return;
    }
    log->info("relaying {} -> {} on domain {}", transport::kRawSampleTopic,
              transport::kAttitudeTopic, bus_config.domain_id);
    while (!shutdown.wait_for(std::chrono::milliseconds(500))) {
    }
    log->info("signal {}: stopping", shutdown.signal_number());
  }();

  // The reader first, so no delivery runs while the writer goes.
  if (reader != nullptr) {
    (void)reader->set_listener(nullptr);
    (void)subscriber->delete_datareader(reader);
  }
  log->info("relayed {} samples, {} write errors", listener.received(), listener.write_errors());
  if (participant->delete_contained_entities() != ReturnCode_t::RETCODE_OK ||
      factory->delete_participant(participant) != ReturnCode_t::RETCODE_OK) {
    log->error("Fast DDS could not delete the participant");
  }
  return exit_code;
}
