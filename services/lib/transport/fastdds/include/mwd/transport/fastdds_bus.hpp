#pragma once
// The Fast DDS backend of MessageBus: one DomainParticipant per bus, topics keyed by tool id,
// QoS from Fast DDS XML profiles (deploy/fastdds/), never from code.
//
// Profiles: participant `participant_profile` (default "mwd_participant"); for topic T (see
// fastdds_topics.hpp) data_writer "T.writer" and data_reader "T.reader", unless
// writer_profiles / reader_profiles name another one for T. On a rig with exclusive ownership
// (a hot-standby solver, docs/RIG.md) the solver's topics (is_owned_topic) use "T.exclusive.X"
// for the profile "T.X": EXCLUSIVE ownership, MANUAL_BY_TOPIC liveliness and a deadline.
// Ownership must match between writer and reader, so every participant of the rig sets it.
// A writer whose profile has MANUAL_BY_TOPIC liveliness asserts it with each write and on a
// timer (the profile's announcement period), so a solver with nothing to write stays owner.
//
// Failures: make_fastdds_bus fails with kIoError when the profiles file cannot be read or the
// participant cannot start, kParseError when Fast DDS cannot parse the file, kInvalidArgument
// when the participant profile does not exist, the security files are not usable (kIoError, see
// fastdds_security.hpp), the domain id is out of range or a profile
// override names an unknown topic. An endpoint (writer or subscription) fails with
// kInvalidArgument when its profile does not exist and kIoError when Fast DDS refuses it.
//
// Threads: handlers run on Fast DDS's receive threads. Destroying a Subscription waits for a
// running handler, so a handler must not destroy its own Subscription. Endpoints keep the
// participant alive: they may outlive the bus object that made them.
//
// Fast DDS keeps XML profiles per process: the first definition of a profile name wins. The
// built-in profiles are loaded once per process; a process should use one profiles source.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "mwd/core/status.hpp"
#include "mwd/transport/message_bus.hpp"

namespace mwd::transport {

inline constexpr int kMaxDomainId = 232;  // the highest id whose UDP ports fit in 16 bits

struct FastDdsBusConfig {
  int domain_id = 0;
  // A Fast DDS XML profiles file. Empty: the profiles built into the binary (the single-host
  // profile of deploy/fastdds/mwd_single_host.xml).
  std::string qos_file;
  // The participant profile to use from that file.
  std::string participant_profile = "mwd_participant";
  // Shown in discovery tools; services pass their own name.
  std::string participant_name = "mwd";
  // DDS Security (fastdds_security.hpp): a directory made by deploy/security/mwd-pki, and the
  // identity in it the participant authenticates as. Empty directory: an unsecured participant.
  std::string security_dir;
  std::string security_identity;
  // topic -> profile name, replacing "<topic>.writer" / "<topic>.reader" for that topic
  // (e.g. {"mwd/attitude", "mwd/attitude.latest.reader"} for a reader that wants the latest
  // solution of each tool on joining).
  std::map<std::string, std::string> writer_profiles;
  std::map<std::string, std::string> reader_profiles;
  // The rig's ownership of the solver's topics: false, SHARED (every reader gets every
  // solver's samples); true, EXCLUSIVE (each tool's samples from the strongest alive solver).
  bool exclusive_ownership = false;
  // This participant's ownership strength on those topics (exclusive only; the primary solver
  // has the highest).
  std::uint32_t ownership_strength = 0;
  // An exclusive writer writes at strength 0 for this long after it is made, then at
  // ownership_strength: a restarted primary takes a tool over only when its own kept history
  // covers what the standby may still be delivering (what a reader drops at the switch is read
  // back from the new owner's history).
  std::chrono::milliseconds ownership_warmup{2000};
  // Received samples that cannot be converted are dropped, counted and logged here;
  // null: spdlog's default logger.
  std::shared_ptr<spdlog::logger> logger;
};

core::Result<std::unique_ptr<MessageBus>> make_fastdds_bus(const FastDdsBusConfig& config);

// The topics whose ownership the rig sets: what a solver writes (attitude, survey stations).
bool is_owned_topic(const std::string& topic);

// The profile an endpoint of `topic` looks up: overrides' entry for it, else topic + suffix
// (".writer", ".reader", ".recorder.reader"); with exclusive ownership, an owned topic's
// "T.X" becomes "T.exclusive.X" (a profile named otherwise is used as it is).
std::string endpoint_profile(const FastDdsBusConfig& config,
                             const std::map<std::string, std::string>& overrides,
                             const std::string& topic, const std::string& suffix);
}  // namespace mwd::transport
