#pragma once
// The PKI of deploy/security/mwd-pki the tests share (openssl takes seconds for all the
// identities): the one ctest's fixture made (MWD_TEST_PKI_DIR), else one made once per test
// process. A test that changes files copies it into its own directory.

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mwd/test/process.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd::test {

// name found on PATH (name itself when it is not: its exec then fails with 127).
inline std::string on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    std::string candidate = dirs.substr(start, end - start) + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return name;
}

inline std::string pki_script() {
  return std::string(MWD_SOURCE_DIR) + "/deploy/security/mwd-pki";
}

// Runs argv to its end; the exit status (-1 when it did not end in time) and its stderr.
struct RunResult {
  int status = -1;
  std::string out;
  std::string err;
};
inline RunResult run(const std::vector<std::string>& argv,
                     std::chrono::milliseconds timeout = std::chrono::seconds(120)) {
  ChildProcess child(argv);
  RunResult result;
  const auto status = child.wait_for_exit(timeout);
  result.status = status ? *status : -1;
  result.out = child.out();
  result.err = child.err();
  return result;
}

class SharedPki {
 public:
  // The PKI of this test process (made on first use; "" when mwd-pki failed, with why in err).
  static const std::string& dir() {
    static SharedPki pki;
    return pki.dir_;
  }
  static const std::string& error() { return instance_error(); }

 private:
  SharedPki() : temp_("mwd-pki") {
    if (std::filesystem::exists(std::string(MWD_TEST_PKI_DIR) + "/mwd-dashboard/permissions.p7s")) {
      dir_ = MWD_TEST_PKI_DIR;
      return;
    }
    const std::string target = temp_.file("pki");
    const RunResult made = run({on_path("bash"), pki_script(), "init", target});
    if (made.status == 0) {
      dir_ = target;
    } else {
      instance_error() = "mwd-pki init failed (" + std::to_string(made.status) + "): " + made.err;
    }
  }
  static std::string& instance_error() {
    static std::string error;
    return error;
  }
  TempDir temp_;
  std::string dir_;
};

// A copy of the shared PKI at `to` (for a test that changes files).
inline bool copy_pki(const std::string& to) {
  if (SharedPki::dir().empty()) return false;
  std::error_code error;
  std::filesystem::copy(SharedPki::dir(), to, std::filesystem::copy_options::recursive, error);
  return !error;
}

inline unsigned file_mode(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return 0xFFFFu;
  return info.st_mode & 07777u;
}

}  // namespace mwd::test
