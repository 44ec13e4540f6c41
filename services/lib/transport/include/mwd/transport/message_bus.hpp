#pragma once
// Transport seams: the services publish and subscribe through these small interfaces and
// never see the backend (Fast DDS today; a test fake in unit tests).
//
// Delivery: a handler is called on a backend thread, one message at a time per subscription;
// it must not block for long. Destroying a Subscription stops its deliveries (the destructor
// waits for a running handler to return).

#include <chrono>
#include <functional>
#include <memory>

#include "mwd/core/status.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::transport {

template <typename Msg>
class Writer {
 public:
  virtual ~Writer() = default;
  // Fails (kIoError) when the backend could not take the message.
  virtual core::Status write(const Msg& message) = 0;
  // Readers of this topic matched now. A volatile reader only gets what is written after it
  // matched: a publisher that must not lose its first messages waits for one.
  virtual int matched_readers() const = 0;
  // Waits until every matched reliable reader has acknowledged what was written, so a
  // publisher that is about to exit does not take its last messages with it. False on timeout.
  virtual bool wait_for_acknowledgments(std::chrono::milliseconds timeout) = 0;
};

struct ReceiveInfo {
  std::int64_t source_timestamp_ns = 0;     // the writer's time of writing
  std::int64_t reception_timestamp_ns = 0;  // this reader's time of arrival
};

template <typename Msg>
using Handler = std::function<void(const Msg&, const ReceiveInfo&)>;

class Subscription {
 public:
  virtual ~Subscription() = default;
};

// One endpoint factory per process. Each create_* fails with a Status that says why (a
// missing QoS profile, a participant that could not start).
class MessageBus {
 public:
  virtual ~MessageBus() = default;

  virtual core::Result<std::unique_ptr<Writer<RawSampleMsg>>> raw_sample_writer() = 0;
  virtual core::Result<std::unique_ptr<Writer<AttitudeMsg>>> attitude_writer() = 0;
  virtual core::Result<std::unique_ptr<Writer<MagCalibrationMsg>>> calibration_writer() = 0;
  virtual core::Result<std::unique_ptr<Writer<SurveyStationMsg>>> survey_station_writer() = 0;
  virtual core::Result<std::unique_ptr<Writer<ServiceHealthMsg>>> health_writer() = 0;
  virtual core::Result<std::unique_ptr<Writer<RigDepthMsg>>> rig_depth_writer() = 0;

  virtual core::Result<std::unique_ptr<Subscription>> subscribe_raw_samples(
      Handler<RawSampleMsg> handler) = 0;
  virtual core::Result<std::unique_ptr<Subscription>> subscribe_attitude(
      Handler<AttitudeMsg> handler) = 0;
  virtual core::Result<std::unique_ptr<Subscription>> subscribe_calibrations(
      Handler<MagCalibrationMsg> handler) = 0;
  virtual core::Result<std::unique_ptr<Subscription>> subscribe_survey_stations(
      Handler<SurveyStationMsg> handler) = 0;
  virtual core::Result<std::unique_ptr<Subscription>> subscribe_health(
      Handler<ServiceHealthMsg> handler) = 0;
  virtual core::Result<std::unique_ptr<Subscription>> subscribe_rig_depth(
      Handler<RigDepthMsg> handler) = 0;
};

// Topic and type names, shared by every backend and by the recorder.
inline constexpr const char* kRawSampleTopic = "mwd/raw_sample";
inline constexpr const char* kAttitudeTopic = "mwd/attitude";
inline constexpr const char* kCalibrationTopic = "mwd/mag_calibration";
inline constexpr const char* kSurveyStationTopic = "mwd/survey_station";
inline constexpr const char* kHealthTopic = "mwd/service_health";
inline constexpr const char* kRigDepthTopic = "mwd/rig_depth";

}  // namespace mwd::transport
