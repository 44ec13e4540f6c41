#include "udp_counters.hpp"

#include <unistd.h>

#include <climits>
#include <fstream>
#include <sstream>
#include <vector>

namespace mwd::bench {

namespace {

std::uint64_t grown(std::uint64_t after, std::uint64_t before) {
  return after >= before ? after - before : 0;
}

// "net:[4026531840]": the same text for two processes in the same namespace.
std::string network_namespace_of(pid_t pid) {
  const std::string link = "/proc/" + std::to_string(pid) + "/ns/net";
  char target[PATH_MAX];
  const ssize_t length = ::readlink(link.c_str(), target, sizeof target - 1);
  if (length <= 0) return {};
  return std::string(target, static_cast<std::size_t>(length));
}

}  // namespace

UdpCounters operator-(const UdpCounters& after, const UdpCounters& before) {
  return {grown(after.in_datagrams, before.in_datagrams),
          grown(after.out_datagrams, before.out_datagrams),
          grown(after.rcvbuf_errors, before.rcvbuf_errors),
          grown(after.sndbuf_errors, before.sndbuf_errors)};
}

core::Result<UdpCounters> read_udp_counters(pid_t pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/net/snmp";
  std::ifstream in(path);
  if (!in) return core::Status{core::StatusCode::kIoError, "cannot read " + path};
  // Two "Udp:" lines: the field names, then their values.
  std::vector<std::string> names;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("Udp:", 0) != 0) continue;
    std::istringstream fields(line.substr(4));
    if (names.empty()) {
      for (std::string name; fields >> name;) names.push_back(name);
      continue;
    }
    UdpCounters counters;
    const std::map<std::string, std::uint64_t*> wanted{{"InDatagrams", &counters.in_datagrams},
                                                       {"OutDatagrams", &counters.out_datagrams},
                                                       {"RcvbufErrors", &counters.rcvbuf_errors},
                                                       {"SndbufErrors", &counters.sndbuf_errors}};
    for (const std::string& name : names) {
      std::uint64_t value = 0;
      if (!(fields >> value)) break;
      if (const auto it = wanted.find(name); it != wanted.end()) *it->second = value;
    }
    return counters;
  }
  return core::Status{core::StatusCode::kIoError, path + " has no Udp counters"};
}

std::map<std::string, UdpCounters> udp_by_namespace(const std::map<std::string, pid_t>& processes) {
  std::map<std::string, std::pair<std::string, UdpCounters>> by_namespace;  // ns -> label, counters
  for (const auto& [name, pid] : processes) {
    const std::string ns = network_namespace_of(pid);
    auto counters = read_udp_counters(pid);
    if (ns.empty() || !counters.ok()) continue;
    auto [entry, added] = by_namespace.try_emplace(ns, name, *counters);
    if (!added) entry->second.first += "+" + name;
  }
  std::map<std::string, UdpCounters> labelled;
  for (const auto& [ns, entry] : by_namespace) labelled[entry.first] = entry.second;
  return labelled;
}

std::map<std::string, UdpCounters> udp_difference(
    const std::map<std::string, UdpCounters>& after,
    const std::map<std::string, UdpCounters>& before) {
  std::map<std::string, UdpCounters> difference;
  for (const auto& [label, counters] : after) {
    const auto it = before.find(label);
    difference[label] = it == before.end() ? counters : counters - it->second;
  }
  return difference;
}

}  // namespace mwd::bench
