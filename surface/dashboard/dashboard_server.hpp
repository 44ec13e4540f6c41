#pragma once
// The dashboard's one port: HTTP for the page (embedded assets) and /api/stats, a WebSocket on
// /ws with the page's JSON stream, and Foxglove's protocol (foxglove.websocket.v1) on any path
// that asks for that subprotocol (docs/DASHBOARD.md). websocketpp on standalone asio, one
// thread: the model and every client live on it; the bus hands messages in through post_*.
//
// Load: the page's stream is one message per tick with the newest attitude of each tool
// (decimation to ServerOptions::browser_rate_hz). Each client has a bounded SendQueue (drop the
// oldest, counted); a client whose queue has not emptied for stall_timeout_s is dropped.
// Refusals, each counted and answered: more than max_clients connections (HTTP 503), a frame
// larger than max_message_bytes (close 1009), a malformed or unsupported Foxglove operation or
// an unknown channel id (a Foxglove status message with level error; the connection stays).
//
// What can fail: start (kIoError: the address cannot be bound or the port is taken).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "dashboard_model.hpp"
#include "foxglove_protocol.hpp"
#include "mwd/core/status.hpp"

namespace mwd::dashboard {

struct ServerOptions {
  std::string address = "127.0.0.1";
  std::uint16_t port = 8080;  // 0: any free port (see DashboardServer::port)
  double browser_rate_hz = 10.0;
  std::size_t max_clients = 64;
  std::size_t max_message_bytes = 64 * 1024;  // of a message from a client
  std::size_t queue_messages = 256;           // per client, then the oldest is dropped
  std::size_t socket_buffer_bytes = 1 << 20;  // held back from a client once this much is unsent
  double stall_timeout_s = 10.0;
};

struct ServerCounters {
  std::uint64_t page_clients = 0;
  std::uint64_t foxglove_clients = 0;
  std::uint64_t connections_accepted = 0;
  std::uint64_t connections_refused = 0;  // over max_clients, or an unknown path
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_dropped = 0;  // oldest dropped from a full client queue
  std::uint64_t clients_dropped = 0;   // stopped reading
  std::uint64_t oversize_messages = 0;
  std::uint64_t malformed_messages = 0;
  std::uint64_t unknown_channels = 0;
  std::uint64_t bus_messages = 0;
};

class DashboardServer {
 public:
  DashboardServer(ServerOptions options, ModelOptions model_options,
                  std::vector<foxglove::Channel> channels, std::shared_ptr<spdlog::logger> logger);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  core::Status start();
  void stop();
  std::uint16_t port() const;

  // From any thread: a change to the model, run on the server's thread with the steady time.
  void post_model(std::function<void(DashboardModel&, std::int64_t now_ns)> update);
  // From any thread: a message on a Foxglove channel. wants() is a cheap check first, so a
  // channel nobody subscribed costs no serialization.
  bool wants(std::uint32_t channel_id) const;
  void post_channel_message(std::uint32_t channel_id, std::string payload,
                            std::uint64_t receive_time_ns);

  ServerCounters counters() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::dashboard
