#include "dashboard_server.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "assets.hpp"
#include "send_queue.hpp"

namespace mwd::dashboard {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using websocketpp::http::status_code::value;
namespace http_status = websocketpp::http::status_code;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Small enough that a client that stops reading fills it soon and is seen to stall, large
// enough for a tick's messages.
constexpr int kSocketSendBufferBytes = 64 * 1024;
constexpr std::int64_t kStatusPeriodNs = 1'000'000'000;

struct Client {
  enum class Kind { kPage, kFoxglove };
  Kind kind = Kind::kPage;
  SendQueue queue;
  std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
  std::int64_t last_drained_ns = 0;
  std::uint64_t dropped_counted = 0;
};

}  // namespace

struct DashboardServer::Impl {
  Impl(ServerOptions server_options, ModelOptions model_options,
       std::vector<foxglove::Channel> channel_list, std::shared_ptr<spdlog::logger> log)
      : options(std::move(server_options)),
        model(model_options),
        channels(std::move(channel_list)),
        logger(std::move(log)) {
    std::uint32_t max_id = 0;
    for (const auto& c : channels) max_id = std::max(max_id, c.id);
    subscriber_counts = std::make_unique<std::atomic<int>[]>(max_id + 1);
    channel_slots = max_id + 1;
    for (std::uint32_t i = 0; i < channel_slots; ++i) subscriber_counts[i] = 0;
  }

  const foxglove::Channel* find_channel(std::uint32_t id) const {
    for (const auto& c : channels) {
      if (c.id == id) return &c;
    }
    return nullptr;
  }

  void configure();
  void on_http(Hdl hdl);
  bool on_validate(Hdl hdl);
  void on_open(Hdl hdl);
  void on_gone(Hdl hdl);
  void on_message(Hdl hdl, WsServer::message_ptr message);
  void on_foxglove_text(Hdl hdl, Client& client, const std::string& text);
  void send_now(Hdl hdl, Client& client, std::string text);
  void schedule_tick();
  void tick();
  void push_to_pages(const std::string& text);
  void drain(Hdl hdl, Client& client, std::int64_t now_ns, std::vector<Hdl>& stalled);
  void drop_stalled(const std::vector<Hdl>& stalled);

  ServerOptions options;
  DashboardModel model;
  std::vector<foxglove::Channel> channels;
  std::shared_ptr<spdlog::logger> logger;
  std::string session_id = std::to_string(wall_ns());

  WsServer server;
  std::thread thread;
  std::unique_ptr<asio::steady_timer> tick_timer;
  std::map<Hdl, Client, std::owner_less<Hdl>> clients;
  std::set<Hdl, std::owner_less<Hdl>> accepted;  // handshake accepted, not yet closed
  std::unique_ptr<std::atomic<int>[]> subscriber_counts;
  std::uint32_t channel_slots = 0;
  std::int64_t last_status_ns = 0;
  std::uint16_t bound_port = 0;

  mutable std::mutex counters_mutex;
  ServerCounters counters;
};

void DashboardServer::Impl::configure() {
  server.clear_access_channels(websocketpp::log::alevel::all);
  server.clear_error_channels(websocketpp::log::elevel::all);
  server.init_asio();
  server.set_reuse_addr(true);
  server.set_listen_backlog(1024);
  server.set_max_message_size(options.max_message_bytes);
  server.set_max_http_body_size(options.max_message_bytes);
  server.set_open_handshake_timeout(5000);
  server.set_close_handshake_timeout(2000);
  server.set_socket_init_handler([](Hdl, asio::ip::tcp::socket& socket) {
    asio::error_code ignored;
    socket.set_option(asio::socket_base::send_buffer_size(kSocketSendBufferBytes), ignored);
    socket.set_option(asio::ip::tcp::no_delay(true), ignored);
  });
  server.set_http_handler([this](Hdl hdl) { on_http(hdl); });
  server.set_validate_handler([this](Hdl hdl) { return on_validate(hdl); });
  server.set_open_handler([this](Hdl hdl) { on_open(hdl); });
  server.set_close_handler([this](Hdl hdl) { on_gone(hdl); });
  server.set_fail_handler([this](Hdl hdl) { on_gone(hdl); });
  server.set_message_handler(
      [this](Hdl hdl, WsServer::message_ptr message) { on_message(hdl, std::move(message)); });
}

void DashboardServer::Impl::on_http(Hdl hdl) {
  auto con = server.get_con_from_hdl(hdl);
  if (con->get_request().get_method() != "GET") {
    con->set_status(http_status::method_not_allowed);
    con->set_body("only GET\n");
    return;
  }
  const std::string& resource = con->get_resource();
  if (resource == "/api/stats") {
    const ServerCounters c = [this] {
      const std::lock_guard<std::mutex> lock(counters_mutex);
      return counters;
    }();
    nlohmann::json stats{{"page_clients", c.page_clients},
                         {"foxglove_clients", c.foxglove_clients},
                         {"connections_accepted", c.connections_accepted},
                         {"connections_refused", c.connections_refused},
                         {"messages_sent", c.messages_sent},
                         {"messages_dropped", c.messages_dropped},
                         {"clients_dropped", c.clients_dropped},
                         {"oversize_messages", c.oversize_messages},
                         {"malformed_messages", c.malformed_messages},
                         {"unknown_channels", c.unknown_channels},
                         {"bus_messages", c.bus_messages},
                         {"tools", model.tool_count()}};
    con->set_status(http_status::ok);
    con->append_header("Content-Type", "application/json");
    con->append_header("Cache-Control", "no-store");
    con->set_body(stats.dump() + "\n");
    return;
  }
  const Asset* asset = find_asset(resource);
  if (asset == nullptr) {
    con->set_status(http_status::not_found);
    con->set_body("not found\n");
    return;
  }
  con->set_status(http_status::ok);
  con->append_header("Content-Type", std::string(asset->content_type));
  con->append_header("Cache-Control", "no-cache");
  con->set_body(std::string(asset->body));
}

bool DashboardServer::Impl::on_validate(Hdl hdl) {
  auto con = server.get_con_from_hdl(hdl);
  const auto refuse = [&](value code, const std::string& why) {
    con->set_status(code);
    con->set_body(why + "\n");
    const std::lock_guard<std::mutex> lock(counters_mutex);
    ++counters.connections_refused;
    return false;
  };
  if (accepted.size() >= options.max_clients) {
    logger->warn("refused a connection from {}: {} clients already", con->get_remote_endpoint(),
                 accepted.size());
    return refuse(http_status::service_unavailable,
                  "too many clients (" + std::to_string(options.max_clients) + ")");
  }
  const auto& protocols = con->get_requested_subprotocols();
  if (std::find(protocols.begin(), protocols.end(), foxglove::kSubprotocol) != protocols.end()) {
    con->select_subprotocol(foxglove::kSubprotocol);
  } else if (con->get_resource() != "/ws") {
    return refuse(http_status::not_found,
                  "no WebSocket here: the page's stream is /ws; Foxglove clients ask for " +
                      std::string(foxglove::kSubprotocol));
  }
  accepted.insert(hdl);
  return true;
}

void DashboardServer::Impl::on_open(Hdl hdl) {
  auto con = server.get_con_from_hdl(hdl);
  Client client{Client::Kind::kPage, SendQueue(options.queue_messages), {}, steady_ns(), 0};
  if (con->get_subprotocol() == foxglove::kSubprotocol) client.kind = Client::Kind::kFoxglove;
  auto [it, inserted] = clients.emplace(hdl, std::move(client));
  {
    const std::lock_guard<std::mutex> lock(counters_mutex);
    ++counters.connections_accepted;
    if (it->second.kind == Client::Kind::kFoxglove) {
      ++counters.foxglove_clients;
    } else {
      ++counters.page_clients;
    }
  }
  logger->info("{} client connected from {}",
               it->second.kind == Client::Kind::kFoxglove ? "Foxglove" : "page",
               con->get_remote_endpoint());
  if (it->second.kind == Client::Kind::kFoxglove) {
    send_now(hdl, it->second, foxglove::server_info("mwd-dashboard", session_id));
    send_now(hdl, it->second, foxglove::advertise(channels));
  } else {
    send_now(hdl, it->second, model.snapshot(steady_ns()).dump());
  }
}

void DashboardServer::Impl::on_gone(Hdl hdl) {
  accepted.erase(hdl);
  auto con = server.get_con_from_hdl(hdl);
  const bool too_big = con->get_local_close_code() == websocketpp::close::status::message_too_big;
  const auto it = clients.find(hdl);
  const std::lock_guard<std::mutex> lock(counters_mutex);
  if (too_big) {
    ++counters.oversize_messages;
    logger->warn("closed a client that sent a message over {} bytes", options.max_message_bytes);
  }
  if (it == clients.end()) return;
  for (const auto& [sub, channel] : it->second.subscriptions) --subscriber_counts[channel];
  if (it->second.kind == Client::Kind::kFoxglove) {
    --counters.foxglove_clients;
  } else {
    --counters.page_clients;
  }
  clients.erase(it);
}

void DashboardServer::Impl::send_now(Hdl hdl, Client& client, std::string text) {
  client.queue.push({std::make_shared<const std::string>(std::move(text)), false});
  // A stalled client is left to the tick: dropping it here would end the caller's client.
  std::vector<Hdl> stalled;
  drain(hdl, client, steady_ns(), stalled);
}

void DashboardServer::Impl::on_message(Hdl hdl, WsServer::message_ptr message) {
  const auto it = clients.find(hdl);
  if (it == clients.end()) return;
  Client& client = it->second;
  if (client.kind == Client::Kind::kPage) return;  // the page only listens
  if (message->get_opcode() != websocketpp::frame::opcode::text) {
    {
      const std::lock_guard<std::mutex> lock(counters_mutex);
      ++counters.malformed_messages;
    }
    send_now(hdl, client,
             foxglove::status(foxglove::StatusLevel::kError,
                              "binary client messages are not supported (no clientPublish)"));
    return;
  }
  on_foxglove_text(hdl, client, message->get_payload());
}

void DashboardServer::Impl::on_foxglove_text(Hdl hdl, Client& client, const std::string& text) {
  auto parsed = foxglove::parse_client_message(text);
  if (!parsed.ok()) {
    {
      const std::lock_guard<std::mutex> lock(counters_mutex);
      ++counters.malformed_messages;
    }
    logger->warn("refused a Foxglove client message: {}", parsed.status().message());
    send_now(
        hdl, client,
        foxglove::status(foxglove::StatusLevel::kError, "refused: " + parsed.status().message()));
    return;
  }
  if (parsed->op == foxglove::ClientMessage::Op::kSubscribe) {
    for (const auto& s : parsed->subscriptions) {
      if (find_channel(s.channel_id) == nullptr) {
        {
          const std::lock_guard<std::mutex> lock(counters_mutex);
          ++counters.unknown_channels;
        }
        send_now(hdl, client,
                 foxglove::status(foxglove::StatusLevel::kError,
                                  "unknown channel id " + std::to_string(s.channel_id)));
        continue;
      }
      if (client.subscriptions.count(s.subscription_id) != 0) {
        send_now(hdl, client,
                 foxglove::status(foxglove::StatusLevel::kError,
                                  "subscription id " + std::to_string(s.subscription_id) +
                                      " is already in use"));
        continue;
      }
      client.subscriptions[s.subscription_id] = s.channel_id;
      ++subscriber_counts[s.channel_id];
    }
    return;
  }
  for (std::uint32_t id : parsed->unsubscribe_ids) {
    const auto found = client.subscriptions.find(id);
    if (found == client.subscriptions.end()) {
      send_now(hdl, client,
               foxglove::status(foxglove::StatusLevel::kWarning,
                                "no subscription " + std::to_string(id) + " to end"));
      continue;
    }
    --subscriber_counts[found->second];
    client.subscriptions.erase(found);
  }
}

void DashboardServer::Impl::drain(Hdl hdl, Client& client, std::int64_t now_ns,
                                  std::vector<Hdl>& stalled) {
  websocketpp::lib::error_code ec;
  auto con = server.get_con_from_hdl(hdl, ec);
  if (ec || con->get_state() != websocketpp::session::state::open) return;
  std::uint64_t sent = 0;
  while (!client.queue.empty() && con->get_buffered_amount() < options.socket_buffer_bytes) {
    OutgoingMessage m = client.queue.pop();
    ec =
        con->send(m.bytes->data(), m.bytes->size(),
                  m.binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
    if (ec) break;
    ++sent;
  }
  // A client keeping up empties its queue; one whose queue stayed full for the timeout is not
  // reading (its kernel buffers may take bursts for a while, so the socket alone does not tell).
  if (client.queue.empty()) {
    client.last_drained_ns = now_ns;
  } else if (static_cast<double>(now_ns - client.last_drained_ns) / 1e9 > options.stall_timeout_s) {
    stalled.push_back(hdl);
  }
  const std::uint64_t newly_dropped = client.queue.dropped() - client.dropped_counted;
  client.dropped_counted = client.queue.dropped();
  const std::lock_guard<std::mutex> lock(counters_mutex);
  counters.messages_sent += sent;
  counters.messages_dropped += newly_dropped;
}

void DashboardServer::Impl::drop_stalled(const std::vector<Hdl>& stalled) {
  for (const Hdl& hdl : stalled) {
    websocketpp::lib::error_code ec;
    auto con = server.get_con_from_hdl(hdl, ec);
    if (ec) continue;
    logger->warn("dropped a client at {}: it read nothing for {} s", con->get_remote_endpoint(),
                 options.stall_timeout_s);
    {
      const std::lock_guard<std::mutex> lock(counters_mutex);
      ++counters.clients_dropped;
    }
    con->terminate(ec);
  }
}

void DashboardServer::Impl::push_to_pages(const std::string& text) {
  const auto shared = std::make_shared<const std::string>(text);
  for (auto& [hdl, client] : clients) {
    if (client.kind == Client::Kind::kPage) client.queue.push({shared, false});
  }
}

void DashboardServer::Impl::schedule_tick() {
  const auto period = std::chrono::nanoseconds(
      static_cast<std::int64_t>(1e9 / std::max(0.1, options.browser_rate_hz)));
  tick_timer->expires_after(period);
  tick_timer->async_wait([this](const asio::error_code& ec) {
    if (ec) return;  // cancelled: stopping
    tick();
    schedule_tick();
  });
}

void DashboardServer::Impl::tick() {
  const std::int64_t now = steady_ns();
  if (auto attitudes = model.take_attitudes()) push_to_pages(attitudes->dump());
  for (const auto& list : model.take_station_lists()) push_to_pages(list.dump());
  if (now - last_status_ns >= kStatusPeriodNs) {
    last_status_ns = now;
    push_to_pages(model.status(now).dump());
  }
  std::vector<Hdl> stalled;
  for (auto& [hdl, client] : clients) drain(hdl, client, now, stalled);
  drop_stalled(stalled);
}

DashboardServer::DashboardServer(ServerOptions options, ModelOptions model_options,
                                 std::vector<foxglove::Channel> channels,
                                 std::shared_ptr<spdlog::logger> logger)
    : impl_(std::make_unique<Impl>(std::move(options), model_options, std::move(channels),
                                   std::move(logger))) {}

DashboardServer::~DashboardServer() {
  stop();
}

core::Status DashboardServer::start() {
  Impl& d = *impl_;
  try {
    d.configure();
    websocketpp::lib::error_code ec;
    d.server.listen(d.options.address, std::to_string(d.options.port), ec);
    if (ec) {
      return {core::StatusCode::kIoError, "cannot listen on " + d.options.address + ":" +
                                              std::to_string(d.options.port) + ": " + ec.message()};
    }
    asio::error_code endpoint_ec;
    d.bound_port = d.server.get_local_endpoint(endpoint_ec).port();
    d.server.start_accept(ec);
    if (ec) return {core::StatusCode::kIoError, "cannot accept: " + ec.message()};
  } catch (const std::exception& e) {
    return {core::StatusCode::kIoError, std::string("cannot start the server: ") + e.what()};
  }
  d.tick_timer = std::make_unique<asio::steady_timer>(d.server.get_io_service());
  d.schedule_tick();
  d.thread = std::thread([&d] {
    // Handlers do not throw; one that did would end the loop, so the loop is restarted.
    while (true) {
      try {
        d.server.run();
        return;
      } catch (const std::exception& e) {
        d.logger->error("server loop: {}", e.what());
      }
    }
  });
  return {};
}

void DashboardServer::stop() {
  Impl& d = *impl_;
  if (!d.thread.joinable()) return;
  asio::post(d.server.get_io_service(), [&d] {
    websocketpp::lib::error_code ec;
    d.server.stop_listening(ec);
    if (d.tick_timer) d.tick_timer->cancel();
    for (auto& [hdl, client] : d.clients) {
      auto con = d.server.get_con_from_hdl(hdl, ec);
      if (!ec) con->terminate(ec);
    }
    d.server.stop();
  });
  d.thread.join();
}

std::uint16_t DashboardServer::port() const {
  return impl_->bound_port;
}

void DashboardServer::post_model(std::function<void(DashboardModel&, std::int64_t)> update) {
  asio::post(impl_->server.get_io_service(), [this, update = std::move(update)] {
    update(impl_->model, steady_ns());
    const std::lock_guard<std::mutex> lock(impl_->counters_mutex);
    ++impl_->counters.bus_messages;
  });
}

bool DashboardServer::wants(std::uint32_t channel_id) const {
  return channel_id < impl_->channel_slots && impl_->subscriber_counts[channel_id] > 0;
}

void DashboardServer::post_channel_message(std::uint32_t channel_id, std::string payload,
                                           std::uint64_t receive_time_ns) {
  asio::post(impl_->server.get_io_service(),
             [this, channel_id, payload = std::move(payload), receive_time_ns] {
               Impl& d = *impl_;
               const std::int64_t now = steady_ns();
               std::vector<Hdl> stalled;
               for (auto& [hdl, client] : d.clients) {
                 for (const auto& [sub, channel] : client.subscriptions) {
                   if (channel != channel_id) continue;
                   client.queue.push({std::make_shared<const std::string>(
                                          foxglove::message_data(sub, receive_time_ns, payload)),
                                      true});
                   d.drain(hdl, client, now, stalled);
                 }
               }
               d.drop_stalled(stalled);
             });
}

ServerCounters DashboardServer::counters() const {
  const std::lock_guard<std::mutex> lock(impl_->counters_mutex);
  return impl_->counters;
}

}  // namespace mwd::dashboard
