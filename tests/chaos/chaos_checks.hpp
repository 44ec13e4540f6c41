#pragma once
// What the chaos run checks at its end, apart from the rig itself: the log store against the
// observer, the recorder's files, the serial line's frames, and shared-memory leftovers.

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "chaos_observer.hpp"
#include "mwd/core/legacy_frame.hpp"
#include "mwd/log_store/log_store.hpp"
#include "mwd/mcap/mcap_reader.hpp"

namespace mwd::test {

// Two values the same, NaN (undefined) equal to NaN.
inline bool same_value(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-9;
}

// "first-last" ranges of the sequences of each tool, for a readable failure message.
inline std::string describe_keys(const std::vector<AttitudeKey>& keys, std::size_t max = 20) {
  std::map<std::string, std::vector<std::uint64_t>> by_tool;
  for (const auto& [tool, seq, t] : keys) by_tool[tool].push_back(seq);
  std::ostringstream out;
  std::size_t shown = 0;
  for (auto& [tool, seqs] : by_tool) {
    std::sort(seqs.begin(), seqs.end());
    out << " " << tool << ":";
    for (std::size_t i = 0; i < seqs.size() && shown < max; ++i, ++shown) {
      std::size_t j = i;
      while (j + 1 < seqs.size() && seqs[j + 1] <= seqs[j] + 1) ++j;
      out << " " << seqs[i] << "-" << seqs[j];
      i = j;
    }
  }
  return out.str();
}

// The attitude rows of the log store, counted by key (a key twice is a duplicate).
struct LoggedAttitudes {
  std::map<AttitudeKey, int> count;
  std::map<AttitudeKey, messages::AttitudeMsg> first;
  std::string error;
};

inline LoggedAttitudes read_logged(const std::string& path) {
  LoggedAttitudes out;
  log_store::LogStoreConfig config;
  config.path = path;
  config.read_only = true;
  auto store = log_store::LogStore::open(config);
  if (!store.ok()) {
    out.error = store.status().message();
    return out;
  }
  const auto status = store.value()->for_each({}, [&](const log_store::StoredAttitude& row) {
    const AttitudeKey key = key_of(row.attitude);
    if (++out.count[key] == 1) out.first.emplace(key, row.attitude);
    return true;
  });
  if (!status.ok()) out.error = status.message();
  return out;
}

// The keys of `wanted` that the log does not hold (the log read once); all of them when the
// log cannot be read.
inline std::set<AttitudeKey> missing_from_log(const std::string& path,
                                              const std::set<AttitudeKey>& wanted) {
  const LoggedAttitudes logged = read_logged(path);
  if (!logged.error.empty()) return wanted;
  std::set<AttitudeKey> missing;
  for (const auto& key : wanted) {
    if (logged.count.count(key) == 0) missing.insert(key);
  }
  return missing;
}

// One recorder file, as read back: its messages' topic, sequence and publish time.
struct RecordedFile {
  bool opened = false;
  bool has_summary = false;
  std::size_t problems = 0;
  std::map<std::string, std::vector<std::uint32_t>> sequences;  // per topic, in file order
  std::vector<std::int64_t> publish_times;
  std::string error;
};

inline RecordedFile read_recording(const std::string& path) {
  RecordedFile out;
  auto reader = mcap::Reader::open(path);
  if (!reader.ok()) {
    out.error = reader.status().message();
    return out;
  }
  out.opened = true;
  out.has_summary = reader->info().has_summary;
  out.problems = reader->info().problems.size();
  const auto status = reader.value().read_messages(
      {}, [&](const mcap::MessageView& m, const mcap::Channel& c, const mcap::Schema*) {
        out.sequences[c.topic].push_back(m.sequence);
        out.publish_times.push_back(static_cast<std::int64_t>(m.publish_time_ns));
        return true;
      });
  if (!status.ok()) out.error = status.message();
  return out;
}

// A recorder numbers each topic's messages from 0 as it receives them: in what a file holds,
// a sequence missing before the last one is a message received and not written.
inline std::string sequence_gaps(const RecordedFile& file) {
  std::ostringstream out;
  for (const auto& [topic, in_file_order] : file.sequences) {
    std::vector<std::uint32_t> seqs = in_file_order;
    std::sort(seqs.begin(), seqs.end());
    for (std::size_t i = 0; i < seqs.size(); ++i) {
      if (seqs[i] != i) {
        out << topic << ": sequence " << seqs[i] << " at position " << i << "; ";
        break;
      }
    }
  }
  return out.str();
}

// The legacy frames' values (0.1 deg) that an attitude can give: the frame of any attitude of
// the line's tool that has all three angles.
inline bool frame_is_an_attitude(const core::LegacyFrameValues& frame,
                                 const std::vector<messages::AttitudeMsg>& attitudes) {
  const auto angle_error = [](double a, double b) {
    return std::abs(std::remainder(a - b, 360.0));
  };
  for (const auto& a : attitudes) {
    if (std::abs(frame.inclination_deg - a.inclination_deg) <= 0.0501 &&
        angle_error(frame.azimuth_deg, a.azimuth_magnetic_deg) <= 0.0501 &&
        angle_error(frame.toolface_deg, a.toolface_deg) <= 0.0501) {
      return true;
    }
  }
  return false;
}

// The shared-memory files a process has mapped (/proc/PID/maps), read while it runs.
inline std::set<std::string> mapped_shm_files(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) files.insert(line.substr(at));
  }
  return files;
}

// Fast DDS's shared-memory port files of one domain (fastrtps_port<P>, its _el and its
// semaphore), P in the domain's port range (7400 + 250 * domain, 250 ports).
// Whether a Fast DDS profiles file gives its participants the shared-memory transport.
inline bool profile_uses_shared_memory(const std::string& qos_file) {
  std::ifstream in(qos_file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.find("<type>SHM</type>") != std::string::npos;
}

inline std::vector<std::string> shm_port_files_of_domain(int domain_id) {
  std::vector<std::string> found;
  const int low = 7400 + 250 * domain_id, high = low + 249;
  DIR* dir = opendir("/dev/shm");
  if (dir == nullptr) return found;
  while (const dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      if (name.rfind(prefix, 0) != 0) continue;
      std::size_t used = 0;
      int port = 0;
      try {
        port = std::stoi(name.substr(prefix.size()), &used);
      } catch (const std::exception&) {
        continue;
      }
      if (port >= low && port <= high) found.push_back("/dev/shm/" + name);
    }
  }
  closedir(dir);
  return found;
}

}  // namespace mwd::test
