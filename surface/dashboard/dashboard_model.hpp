#pragma once
// What the page shows, kept from the bus messages: the newest attitude of every tool, each
// tool's survey stations with their trajectory (minimum curvature, mwd::core::survey), the rig
// depth and every service's health, with when each arrived. It hands out the page's JSON
// messages: a snapshot for a new client, the attitudes that arrived since the last tick (newest
// per tool: the decimated stream), the station lists that changed, and a status with ages.
//
// Single-threaded (the server's loop drives it); times are steady-clock ns given by the caller.
// Nothing here fails: a station the trajectory refuses is kept, marked excluded with the reason.

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mwd/core/survey/trajectory.hpp"
#include "mwd/transport/messages.hpp"

namespace mwd::dashboard {

struct ModelOptions {
  core::survey::NorthKind north = core::survey::NorthKind::kTrue;  // the azimuth shown
  double vs_azimuth_deg = 0.0;                                     // vertical section azimuth
  // A service whose health is older than this is shown as not alive.
  double health_timeout_s = 10.0;
};

class DashboardModel {
 public:
  explicit DashboardModel(ModelOptions options);

  void on_attitude(const transport::AttitudeMsg& msg, std::int64_t now_ns);
  void on_station(const transport::SurveyStationMsg& msg, std::int64_t now_ns);
  void on_depth(const transport::RigDepthMsg& msg, std::int64_t now_ns);
  void on_health(const transport::ServiceHealthMsg& msg, std::int64_t now_ns);

  // {"type":"snapshot", ...}: everything, for a client that just connected.
  nlohmann::json snapshot(std::int64_t now_ns) const;
  // {"type":"attitudes","items":[...]} with the newest attitude of each tool that had one
  // since the last call; nullopt when none did.
  std::optional<nlohmann::json> take_attitudes();
  // {"type":"stations","tool":...,"rows":[...]} for each tool whose stations changed.
  std::vector<nlohmann::json> take_station_lists();
  // {"type":"status",...}: ages of the newest attitude per tool and of the depth, health.
  nlohmann::json status(std::int64_t now_ns) const;

  std::size_t tool_count() const { return tools_.size(); }

 private:
  struct Tool {
    transport::AttitudeMsg latest;
    std::int64_t received_ns = 0;
    std::uint64_t received = 0;
    std::vector<transport::SurveyStationMsg> stations;
  };
  struct Health {
    transport::ServiceHealthMsg latest;
    std::int64_t received_ns = 0;
  };

  nlohmann::json attitude_json(const Tool& tool) const;
  nlohmann::json station_rows(const Tool& tool) const;
  nlohmann::json health_json(std::int64_t now_ns) const;
  nlohmann::json config_json() const;

  ModelOptions options_;
  std::map<std::string, Tool> tools_;
  std::set<std::string> fresh_attitudes_;
  std::set<std::string> changed_stations_;
  std::optional<transport::RigDepthMsg> depth_;
  std::int64_t depth_received_ns_ = 0;
  std::map<std::string, Health> health_;
};

}  // namespace mwd::dashboard
