#pragma once
// The acquisition service: asks every source for a sample once per tick, at a steady rate
// with absolute deadlines (pacing.hpp), and publishes each as a RawSampleMsg; publishes a
// ServiceHealthMsg every health period and once at the end.
//
// Sequence numbers start at 0 for each tool and have no gaps between published samples; a
// tick whose read fails publishes nothing for that tool (counted, logged) and the next tick
// asks for the same sequence number. A sample the bus refuses is counted and logged, and its
// number is not reused, so a reader sees the gap. tool_id and sequence of each message are
// set here, whatever the source put in them.
//
// Health counters (ServiceHealthMsg): samples_received = samples read from the sources,
// samples_rejected = failed reads + refused writes, solutions_published = samples published;
// detail = skipped ticks, flagged samples and each source's detail.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "mwd/acquisition/pacing.hpp"
#include "mwd/acquisition/sample_source.hpp"
#include "mwd/core/status.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::acquisition {

struct AcquisitionConfig {
  double rate_hz = 10.0;
  std::uint64_t max_samples = 0;  // per tool; 0: until stopped or every source has ended
  double health_interval_s = 5.0;
  // Before the first sample, wait up to this long for a reader of the raw-sample topic, so a
  // rig started all at once does not lose its first samples to discovery; 0: do not wait.
  double wait_for_readers_s = 0.0;
  // How many readers to wait for: a rig with a solver and a recorder waits for both, or the
  // one discovered later misses the first samples.
  int min_readers = 1;
  std::string service_name = "mwd-acquisition";
};

struct AcquisitionCounters {
  std::uint64_t ticks = 0;
  std::uint64_t skipped_ticks = 0;
  std::uint64_t samples_read = 0;
  std::uint64_t read_failures = 0;
  std::uint64_t published = 0;
  std::uint64_t publish_failures = 0;
  std::uint64_t flagged = 0;  // published with a sensor status bit set
  std::uint64_t health_reports = 0;
};

class AcquisitionService {
 public:
  using SampleObserver =
      std::function<void(std::size_t source_index, const transport::RawSampleMsg& sample)>;

  // logger may be null (no logging). The clock is not owned.
  AcquisitionService(AcquisitionConfig config, transport::MessageBus& bus,
                     std::vector<std::unique_ptr<SampleSource>> sources, PacingClock& clock,
                     std::shared_ptr<spdlog::logger> logger);

  // Called for every published sample, on the service's thread (e.g. a truth CSV writer).
  void set_sample_observer(SampleObserver observer) { observer_ = std::move(observer); }

  // Runs until stop_requested() is true, max_samples were published for every tool, or every
  // source has ended. Fails (kInvalidArgument) on a rate that is not positive or no sources,
  // and with the bus Status when a writer cannot be created.
  core::Status run(const std::function<bool()>& stop_requested);

  const AcquisitionCounters& counters() const { return counters_; }
  // The next sequence number of source i (= samples published or refused so far).
  std::uint64_t next_sequence(std::size_t i) const { return tools_.at(i).next_sequence; }

 private:
  struct ToolState {
    std::uint64_t next_sequence = 0;
    bool ended = false;
  };

  void tick(std::int64_t tick_wall_ns);
  void publish_health();
  bool done() const;

  AcquisitionConfig config_;
  transport::MessageBus& bus_;
  std::vector<std::unique_ptr<SampleSource>> sources_;
  std::vector<ToolState> tools_;
  PacingClock& clock_;
  std::shared_ptr<spdlog::logger> logger_;
  SampleObserver observer_;
  std::unique_ptr<transport::Writer<transport::RawSampleMsg>> sample_writer_;
  std::unique_ptr<transport::Writer<transport::ServiceHealthMsg>> health_writer_;
  AcquisitionCounters counters_;
};

}  // namespace mwd::acquisition
