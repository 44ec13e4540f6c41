#pragma once
// The kernel's UDP counters of the network namespace a process is in (/proc/<pid>/net/snmp), so
// that a run can tell datagrams dropped by a full socket buffer from datagrams lost on the wire.
// Processes on one host share one namespace, and so one set of counters: they are grouped by
// namespace, each group labelled by its processes' names joined with '+'.
//
// Failures: read_udp_counters fails (kIoError) when the file cannot be read (the process
// exited) or has no Udp lines; udp_by_namespace leaves out a process it cannot read.

#include <sys/types.h>

#include <cstdint>
#include <map>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::bench {

struct UdpCounters {
  std::uint64_t in_datagrams = 0;
  std::uint64_t out_datagrams = 0;
  std::uint64_t rcvbuf_errors = 0;  // dropped: the receiving socket's buffer was full
  std::uint64_t sndbuf_errors = 0;  // refused: the sending socket's buffer was full
};

// What was counted from `before` to `after` (counters only grow; a smaller one reads as 0).
UdpCounters operator-(const UdpCounters& after, const UdpCounters& before);

core::Result<UdpCounters> read_udp_counters(pid_t pid);

// Label ("mwd-gateway+mwd-solver") -> counters of that namespace, for processes name -> pid.
std::map<std::string, UdpCounters> udp_by_namespace(const std::map<std::string, pid_t>& processes);

// after - before per label; a label missing from `before` counts from zero.
std::map<std::string, UdpCounters> udp_difference(const std::map<std::string, UdpCounters>& after,
                                                  const std::map<std::string, UdpCounters>& before);

}  // namespace mwd::bench
