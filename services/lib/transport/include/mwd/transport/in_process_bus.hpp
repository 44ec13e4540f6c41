#pragma once
// A MessageBus inside one process, for unit tests of the services: writes are delivered
// synchronously, on the writer's thread, to every subscription of the topic. Late
// subscribers get the last calibration of each tool and the last depth of each well (as the
// durable DDS topics would).

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "mwd/transport/message_bus.hpp"

namespace mwd::transport {

class InProcessBus final : public MessageBus {
 public:
  InProcessBus();
  ~InProcessBus() override;

  core::Result<std::unique_ptr<Writer<RawSampleMsg>>> raw_sample_writer() override;
  core::Result<std::unique_ptr<Writer<AttitudeMsg>>> attitude_writer() override;
  core::Result<std::unique_ptr<Writer<MagCalibrationMsg>>> calibration_writer() override;
  core::Result<std::unique_ptr<Writer<SurveyStationMsg>>> survey_station_writer() override;
  core::Result<std::unique_ptr<Writer<ServiceHealthMsg>>> health_writer() override;
  core::Result<std::unique_ptr<Writer<RigDepthMsg>>> rig_depth_writer() override;

  core::Result<std::unique_ptr<Subscription>> subscribe_raw_samples(
      Handler<RawSampleMsg> handler) override;
  core::Result<std::unique_ptr<Subscription>> subscribe_attitude(
      Handler<AttitudeMsg> handler) override;
  core::Result<std::unique_ptr<Subscription>> subscribe_calibrations(
      Handler<MagCalibrationMsg> handler) override;
  core::Result<std::unique_ptr<Subscription>> subscribe_survey_stations(
      Handler<SurveyStationMsg> handler) override;
  core::Result<std::unique_ptr<Subscription>> subscribe_health(
      Handler<ServiceHealthMsg> handler) override;
  core::Result<std::unique_ptr<Subscription>> subscribe_rig_depth(
      Handler<RigDepthMsg> handler) override;

  struct State;  // shared with the endpoints, which may outlive nothing but each other

 private:
  std::shared_ptr<State> state_;
};

}  // namespace mwd::transport
