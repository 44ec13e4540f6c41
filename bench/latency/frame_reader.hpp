#pragma once
// Reads the pty master on its own thread, decodes legacy frames and matches them to tool 0's
// samples in the timeline (frame_sequence_residue, see tool_simulator.hpp). A hang-up (nobody
// has the slave open yet) and read errors are waited out; nothing here fails.

#include <atomic>
#include <thread>

#include "latency_stats.hpp"

namespace mwd::bench {

class FrameReader {
 public:
  FrameReader(int master_fd, FrameTimeline& timeline)
      : fd_(master_fd), timeline_(timeline), thread_([this] { run(); }) {}
  ~FrameReader() {
    stop_.store(true);
    thread_.join();
  }
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

 private:
  void run();

  int fd_;
  FrameTimeline& timeline_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mwd::bench
