#pragma once
// The seam between "what was received" (a DDS reader, or a test) and "where it goes" (an MCAP
// file): a sample as it travelled, with its two timestamps. Nothing here fails.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mwd::recorder {

struct ReceivedSample {
  std::size_t topic_index = 0;              // into the recorded topic list
  std::vector<std::uint8_t> data;           // the serialized payload, encapsulation header included
  std::int64_t source_timestamp_ns = 0;     // the writer's time of writing
  std::int64_t reception_timestamp_ns = 0;  // the recorder's time of arrival
};

// Where received samples go. Called from receive threads: an implementation is thread-safe
// and does not block for long.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_sample(ReceivedSample&& sample) = 0;
};

}  // namespace mwd::recorder
