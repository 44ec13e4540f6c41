#pragma once
// A process's resident memory and open file descriptors, from /proc: what a soak watches for
// growth.

#include <dirent.h>
#include <sys/types.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace mwd::test {

struct ProcessResources {
  std::uint64_t rss_kib = 0;  // VmRSS
  std::uint64_t fds = 0;      // entries of /proc/PID/fd
};

// Nothing when the process is gone (or not ours to read).
inline std::optional<ProcessResources> process_resources(pid_t pid) {
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream status(dir + "/status");
  if (!status) return std::nullopt;
  ProcessResources out;
  bool has_rss = false;
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) {
      std::istringstream(line.substr(6)) >> out.rss_kib;
      has_rss = true;
    }
  }
  DIR* fds = opendir((dir + "/fd").c_str());
  if (fds == nullptr || !has_rss) {
    if (fds != nullptr) closedir(fds);
    return std::nullopt;
  }
  while (const dirent* entry = readdir(fds)) {
    if (entry->d_name[0] != '.') ++out.fds;
  }
  closedir(fds);
  return out;
}

}  // namespace mwd::test
