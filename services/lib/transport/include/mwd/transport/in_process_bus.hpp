#pragma once
// A MessageBus inside one process, for unit tests of the services: it carries every topic both
// ways. Writes are delivered synchronously, on the writer's thread, to every subscription of the
// topic. Late subscribers get the last calibration of each tool and the last depth of each well
// (as the durable DDS topics would). The attitude history is a second attitude topic, live only
// (nothing kept).

#include <memory>

#include "mwd/messages/topics.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::transport {

template <typename Msg>
class InProcessTopic;

class InProcessBus final : public MessageBus {
 public:
  InProcessBus();
  ~InProcessBus() override;

 private:
  template <typename Msg>
  void carry(std::shared_ptr<InProcessTopic<Msg>>& topic);

  template <typename Msg>
  using TopicSlot = std::shared_ptr<InProcessTopic<Msg>>;
  messages::ForEachMessage<TopicSlot> topics_;
  TopicSlot<AttitudeMsg> attitude_history_;
};

}  // namespace mwd::transport
