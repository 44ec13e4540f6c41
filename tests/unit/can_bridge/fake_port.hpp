#pragma once
// A FramePort for unit tests: what is sent is kept; what is received comes from a script of
// frames, error frames and failures.

#include <deque>
#include <vector>

#include "mwd/can/frame_port.hpp"

namespace mwd::can_bridge::testing {

struct ScriptedReceive {
  std::optional<can::ReceivedFrame> frame;  // nullopt: a timeout
  bool fail = false;                        // receive() fails (e.g. interface down)
};

class FakePort final : public can::FramePort {
 public:
  core::Status send(const can::CanFrame& frame) override {
    if (fail_sends_after_ >= 0 && static_cast<int>(sent.size()) >= fail_sends_after_) {
      ++counters_.send_failures;
      return {core::StatusCode::kIoError, "fake: transmit queue full"};
    }
    sent.push_back(frame);
    ++counters_.frames_sent;
    return {};
  }
  core::Result<std::optional<can::ReceivedFrame>> receive(std::chrono::milliseconds) override {
    if (script.empty()) return std::optional<can::ReceivedFrame>{};
    ScriptedReceive next = script.front();
    script.pop_front();
    if (next.fail) return core::Status{core::StatusCode::kIoError, "fake: interface went down"};
    return next.frame;
  }
  can::PortCounters counters() const override { return counters_; }

  void fail_sends_after(int frames) { fail_sends_after_ = frames; }
  void push(const can::CanFrame& frame, std::int64_t t_ns = 1000) {
    can::ReceivedFrame r;
    r.frame = frame;
    r.receive_time_ns = t_ns;
    script.push_back({r, false});
  }
  void push_error(std::uint32_t error_class, std::uint8_t data1 = 0) {
    can::ReceivedFrame r;
    r.error = can::BusError{error_class, {0, data1, 0, 0, 0, 0, 0, 0}};
    script.push_back({r, false});
  }
  void push_failure() { script.push_back({std::nullopt, true}); }

  std::vector<can::CanFrame> sent;
  std::deque<ScriptedReceive> script;

 private:
  int fail_sends_after_ = -1;
  can::PortCounters counters_;
};

template <typename Msg>
class CollectingWriter final : public transport::Writer<Msg> {
 public:
  core::Status write(const Msg& m) override {
    messages.push_back(m);
    return {};
  }
  int matched_readers() const override { return 1; }
  bool wait_for_acknowledgments(std::chrono::milliseconds) override { return true; }
  std::vector<Msg> messages;
};

}  // namespace mwd::can_bridge::testing
