#pragma once
// Publishes recorded payloads on the rig's topics: one writer per replayed channel with the
// verbatim payload type and the topic's writer profile ("T.writer", or bus.writer_profiles),
// so durability and reliability are the rig's. Instance keys are computed from the payload
// with the rig's type support.
//
// What can fail: create (the DdsSession failures), add_channel (kInvalidArgument: not a rig
// topic or type, or a missing profile; kIoError: Fast DDS refused the writer), publish
// (kInvalidArgument: unknown channel; kIoError: Fast DDS did not take it, e.g. a payload whose
// key cannot be decoded).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "mwd/core/status.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::recorder {

class DdsReplayer {
 public:
  static core::Result<std::unique_ptr<DdsReplayer>> create(const transport::FastDdsBusConfig& bus);
  ~DdsReplayer();
  DdsReplayer(const DdsReplayer&) = delete;
  DdsReplayer& operator=(const DdsReplayer&) = delete;

  core::Status add_channel(std::uint16_t channel_id, const std::string& topic,
                           const std::string& type_name);
  core::Status publish(std::uint16_t channel_id, const std::uint8_t* data, std::size_t size);

  // Waits until every writer has a matched reader, the timeout passes or stop() is true;
  // returns the topics still without a reader.
  std::vector<std::string> wait_for_readers(std::chrono::milliseconds timeout,
                                            const std::function<bool()>& stop);
  // Waits until every matched reliable reader acknowledged everything; false on timeout.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);

  struct Impl;

 private:
  explicit DdsReplayer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::recorder
