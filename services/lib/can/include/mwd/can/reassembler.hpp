#pragma once
// Streaming reassembly of samples from CAN frames, per node id. Frames are pushed in arrival
// order; a sample is emitted once its three frames (same node, same 16-bit sequence) arrived.
// Frames of different sequences are never joined.
//
// Rules (docs/CAN.md):
// - The 16-bit sequence is extended to 64 bits per node: a frame belongs to the sequence
//   nearest to the newest one seen (a signed 16-bit difference), so 65535 -> 0 counts on.
// - Up to `reorder_window` sequences of a node may be open at once; when a frame of a newer
//   sequence pushes an incomplete one out of the window it is dropped and counted. Emitting a
//   sample also drops older incomplete ones, so emitted sequences always increase.
// - Every frame that does not end up in an emitted sample is counted under one reason.
//
// What can fail: create() refuses (kInvalidArgument) a node id outside 1..127, a node listed
// twice, no nodes, or a reorder window outside 1..16. push() never fails: bad frames are counted.

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "mwd/can/frame_codec.hpp"
#include "mwd/core/status.hpp"

namespace mwd::can {

struct ReassemblerConfig {
  std::vector<std::uint8_t> node_ids{1};
  std::uint32_t reorder_window = 2;  // sequences per node that may be open at once
};

struct ReassemblyCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t samples_emitted = 0;
  std::uint64_t incomplete_samples_dropped = 0;  // a newer sequence came before completion
  std::uint64_t duplicate_frames = 0;            // a frame kind already held for its sequence
  std::uint64_t out_of_order_frames = 0;         // arrived after a newer sequence; still assembled
  std::uint64_t late_frames = 0;                 // for a sequence already emitted or dropped
  std::uint64_t unknown_id_frames = 0;  // not one of our function codes, or node not configured
  std::uint64_t wrong_dlc_frames = 0;
  std::uint64_t malformed_frames = 0;  // a field value no encoder produces
  std::uint64_t node_restarts = 0;     // restart_node() calls
};

class Reassembler {
 public:
  static core::Result<Reassembler> create(const ReassemblerConfig& config);

  // Takes one frame; returns the sample it completed, if any (sequence extended to 64 bits).
  std::optional<CanSample> push(const CanFrame& frame);

  // Forgets a node's sequence after the tool restarted (e.g. on its CANopen boot-up message):
  // open samples are dropped and counted, and the next frame continues the 64-bit sequence at
  // the newest one + 1, whatever its wire value. Fails (kInvalidArgument) for a node that is
  // not configured.
  core::Status restart_node(std::uint8_t node_id);

  const ReassemblyCounters& counters() const { return counters_; }

 private:
  struct Pending {
    std::array<bool, kFrameKindCount> have{};
    CanSample sample;
  };
  struct NodeState {
    bool started = false;
    std::uint64_t newest = 0;       // newest extended sequence seen
    std::uint16_t newest_wire = 0;  // its value on the wire
    bool restarted = false;         // the next frame starts a new run of wire sequences
    // Sequences <= closed_upto are emitted or dropped (valid once `closed` is true).
    bool closed = false;
    std::uint64_t closed_upto = 0;
    std::optional<std::uint64_t> last_emitted;
    std::map<std::uint64_t, Pending> pending;
  };

  Reassembler(std::uint32_t reorder_window, std::map<std::uint8_t, NodeState> nodes)
      : reorder_window_(reorder_window), nodes_(std::move(nodes)) {}
  void close_upto(NodeState& node, std::uint64_t sequence);

  std::uint32_t reorder_window_;
  std::map<std::uint8_t, NodeState> nodes_;
  ReassemblyCounters counters_;
};

}  // namespace mwd::can
