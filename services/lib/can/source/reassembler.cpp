#include "mwd/can/reassembler.hpp"

#include <string>
#include <utility>

namespace mwd::can {
namespace {
constexpr std::uint32_t kMaxReorderWindow = 16;
}  // namespace

core::Result<Reassembler> Reassembler::create(const ReassemblerConfig& config) {
  if (config.node_ids.empty()) {
    return core::Status(core::StatusCode::kInvalidArgument, "no CAN node ids configured");
  }
  if (config.reorder_window < 1 || config.reorder_window > kMaxReorderWindow) {
    return core::Status(
        core::StatusCode::kInvalidArgument,
        "reorder window " + std::to_string(config.reorder_window) + " is outside 1..16");
  }
  std::map<std::uint8_t, NodeState> nodes;
  for (const std::uint8_t id : config.node_ids) {
    if (id < kMinNodeId || id > kMaxNodeId) {
      return core::Status(core::StatusCode::kInvalidArgument,
                          "CAN node id " + std::to_string(id) + " is outside 1..127");
    }
    if (!nodes.emplace(id, NodeState{}).second) {
      return core::Status(core::StatusCode::kInvalidArgument,
                          "CAN node id " + std::to_string(id) + " is listed twice");
    }
  }
  return Reassembler(config.reorder_window, std::move(nodes));
}

// Closes every sequence up to `sequence`, counting the incomplete samples it drops.
void Reassembler::close_upto(NodeState& node, std::uint64_t sequence) {
  while (!node.pending.empty() && node.pending.begin()->first <= sequence) {
    node.pending.erase(node.pending.begin());
    ++counters_.incomplete_samples_dropped;
  }
  if (!node.closed || sequence > node.closed_upto) {
    node.closed = true;
    node.closed_upto = sequence;
  }
}

core::Status Reassembler::restart_node(std::uint8_t node_id) {
  const auto it = nodes_.find(node_id);
  if (it == nodes_.end()) {
    return {core::StatusCode::kInvalidArgument,
            "CAN node id " + std::to_string(node_id) + " is not configured"};
  }
  NodeState& node = it->second;
  ++counters_.node_restarts;
  if (node.started) {
    close_upto(node, node.newest);
    node.restarted = true;
  }
  return core::Status::ok_status();
}

std::optional<CanSample> Reassembler::push(const CanFrame& frame) {
  ++counters_.frames_received;
  const auto kind = frame_kind_of(frame.id);
  const auto node_it = nodes_.find(node_id_of(frame.id));
  if (!kind || node_it == nodes_.end()) {
    ++counters_.unknown_id_frames;
    return std::nullopt;
  }
  if (frame.dlc != kFrameDlc) {
    ++counters_.wrong_dlc_frames;
    return std::nullopt;
  }
  const auto fields = decode_frame(frame);
  if (!fields.ok()) {
    ++counters_.malformed_frames;
    return std::nullopt;
  }
  NodeState& node = node_it->second;

  // Extend the 16-bit sequence: the nearest sequence to the newest one seen.
  std::uint64_t sequence = fields->sequence;
  if (node.started && node.restarted) {
    sequence = node.newest + 1;
    node.restarted = false;
  } else if (node.started) {
    const auto delta =
        static_cast<std::int16_t>(static_cast<std::uint16_t>(fields->sequence - node.newest_wire));
    if (delta < 0 && static_cast<std::uint64_t>(-static_cast<std::int64_t>(delta)) > node.newest) {
      ++counters_.late_frames;  // before the first sequence this node ever sent
      return std::nullopt;
    }
    sequence = node.newest + static_cast<std::uint64_t>(static_cast<std::int64_t>(delta));
  }

  if (node.closed && sequence <= node.closed_upto) {
    if (node.last_emitted && sequence == *node.last_emitted) {
      ++counters_.duplicate_frames;
    } else {
      ++counters_.late_frames;
    }
    return std::nullopt;
  }

  const bool after_newer = node.started && sequence < node.newest;
  if (!node.started || sequence > node.newest) {
    node.started = true;
    node.newest = sequence;
    node.newest_wire = fields->sequence;
    if (sequence >= reorder_window_) {
      close_upto(node, sequence - reorder_window_);
    }
  }

  Pending& pending = node.pending[sequence];
  const auto k = static_cast<std::size_t>(fields->kind);
  if (pending.have[k]) {
    ++counters_.duplicate_frames;
    return std::nullopt;
  }
  pending.have[k] = true;
  if (after_newer) {
    ++counters_.out_of_order_frames;
  }
  merge_fields(fields->kind, fields->values, pending.sample);
  for (const bool have : pending.have) {
    if (!have) return std::nullopt;
  }

  CanSample sample = pending.sample;
  sample.node_id = node_it->first;
  sample.sequence = sequence;
  node.pending.erase(sequence);
  close_upto(node, sequence);  // older incomplete samples can no longer be emitted in order
  node.last_emitted = sequence;
  ++counters_.samples_emitted;
  return sample;
}

}  // namespace mwd::can
