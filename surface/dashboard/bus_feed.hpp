#pragma once
// The dashboard's side of the bus, in one place: typed subscriptions (MessageBus) feed the
// page's model and the `json` Foxglove channels; the recorder's verbatim readers
// (mwd::recorder::DdsRecorder) feed the `cdr` channels with the bytes as they were on the bus.
// The raw samples (json and cdr) are read only while a Foxglove client has subscribed to them;
// every other topic is read verbatim from the start (bus_feed.cpp says why).
// Channel ids: for the i-th rig topic (transport::fastdds_topics()), 2i+1 is cdr, 2i+2 json.
//
// What can fail: start (a subscription or reader the bus refused, with its Status).

#include <memory>

#include <spdlog/spdlog.h>
#include <vector>

#include "dashboard_server.hpp"
#include "foxglove_protocol.hpp"
#include "mwd/core/status.hpp"
#include "mwd/transport/fastdds_bus.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::dashboard {

// Every rig topic twice: cdr (omgidl schema: the IDL) and json (jsonschema).
std::vector<foxglove::Channel> rig_channels();

class BusFeed {
 public:
  // bus: the typed subscriptions; raw_bus: the config of the verbatim readers' participant.
  static core::Result<std::unique_ptr<BusFeed>> start(transport::MessageBus& bus,
                                                      const transport::FastDdsBusConfig& raw_bus,
                                                      DashboardServer& server,
                                                      std::shared_ptr<spdlog::logger> logger);
  ~BusFeed();
  BusFeed(const BusFeed&) = delete;
  BusFeed& operator=(const BusFeed&) = delete;

  struct Impl;

 private:
  explicit BusFeed(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::dashboard
