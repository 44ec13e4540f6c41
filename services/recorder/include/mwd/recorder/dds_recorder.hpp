#pragma once
// Records rig topics from Fast DDS: one reader per topic with the verbatim payload type, each
// sample handed to a SampleSink with its source and reception timestamps.
//
// Reader QoS: the topic's reader profile ("T.reader", or bus.reader_profiles) with the history
// made KEEP_ALL and deep resource limits: the rig's readers keep 100 samples per tool, and a
// recorder must never overwrite a sample it has not taken yet. Durability stays the profile's,
// so a durable topic's kept samples (the latest calibration) are recorded on joining.
// The channel QoS stored in the file is that of the topic's writer profile ("T.writer"): what
// the rig's writers use, and what a replay publishes with.
//
// What can fail: create (the DdsSession failures; kInvalidArgument for a topic that is not the
// rig's or a missing profile), start (kIoError: Fast DDS refused a reader). Losses Fast DDS
// reports (sample lost / rejected) are counted per topic, never hidden.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/recorder/received_sample.hpp"
#include "mwd/recorder/record_writer.hpp"
#include "mwd/transport/fastdds_bus.hpp"

namespace mwd::recorder {

struct TopicCounts {
  std::uint64_t received = 0;
  std::uint64_t lost = 0;      // Fast DDS: samples that never reached this reader
  std::uint64_t rejected = 0;  // Fast DDS: refused for lack of resources
};

class DdsRecorder {
 public:
  static core::Result<std::unique_ptr<DdsRecorder>> create(const transport::FastDdsBusConfig& bus,
                                                           const std::vector<std::string>& topics);
  ~DdsRecorder();
  DdsRecorder(const DdsRecorder&) = delete;
  DdsRecorder& operator=(const DdsRecorder&) = delete;

  // The recorded topics, in the order given, with type, IDL and QoS: what the file describes.
  const std::vector<RecordTopic>& topics() const;
  // Creates the readers; from now on samples reach the sink (on Fast DDS threads).
  core::Status start(SampleSink& sink);
  // Deletes the readers: no sample reaches the sink after it returns.
  void stop();
  TopicCounts counts(std::size_t topic_index) const;
  // Writers matched now, per topic (to see the rig is there).
  int matched_writers(std::size_t topic_index) const;

  struct Impl;

 private:
  explicit DdsRecorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::recorder
