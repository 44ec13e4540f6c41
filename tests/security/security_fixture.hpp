#pragma once
// The PKI of deploy/security/mwd-pki the tests share (openssl takes seconds for all the
// identities): the one ctest's fixture made (MWD_TEST_PKI_DIR), else one made once per test
// process. A test that changes files copies it into its own directory.

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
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

// Certificates that expired long ago (2020-01-01 to 2020-01-02), made with `openssl ca`, which
// takes explicit dates (x509 -req and req -x509 only count days from now). `work` is a scratch
// directory of the test's. Each returns openssl's complaint, or "" when done.
namespace expired {

inline std::string ca_config(const std::string& work) {
  std::string config = work + "/past-ca.cnf";
  std::ofstream(config) << "[ca]\ndefault_ca = past\n[past]\ndatabase = " << work
                        << "/index.txt\nnew_certs_dir = " << work << "\nserial = " << work
                        << "/serial\ndefault_md = sha256\npolicy = any\n"
                           "[any]\ncommonName = supplied\norganizationName = optional\n"
                           "[ca_ext]\nbasicConstraints = critical,CA:TRUE\n"
                           "keyUsage = critical,keyCertSign,cRLSign,digitalSignature\n";
  const std::ofstream empty_index(work + "/index.txt", std::ios::trunc);
  std::ofstream(work + "/serial", std::ios::trunc) << "01\n";
  return config;
}

inline std::string past_dates_error(const RunResult& made) {
  return made.status == 0 ? "" : "openssl ca failed: " + made.err;
}

// Replaces NAME's certificate in pki with one of the same key and subject, signed by the
// identity CA, that has expired.
inline std::string identity(const std::string& pki, const std::string& name,
                            const std::string& work) {
  std::filesystem::create_directories(work);
  const std::string openssl = on_path("openssl"), csr = work + "/" + name + ".csr";
  const RunResult request = run({openssl, "req", "-new", "-key", pki + "/" + name + "/key.pem",
                                 "-subj", "/CN=" + name, "-out", csr});
  if (request.status != 0) return "openssl req failed: " + request.err;
  return past_dates_error(
      run({openssl, "ca", "-config", ca_config(work), "-batch", "-notext", "-cert",
           pki + "/identity_ca.pem", "-keyfile", pki + "/private/identity_ca.key", "-startdate",
           "20200101000000Z", "-enddate", "20200102000000Z", "-in", csr, "-out",
           pki + "/" + name + "/cert.pem"}));
}

// Replaces the CA of `role` (identity, permissions) with one of the same key and subject that
// has expired.
inline std::string ca(const std::string& pki, const std::string& role, const std::string& work) {
  std::filesystem::create_directories(work);
  const std::string openssl = on_path("openssl"), csr = work + "/" + role + "_ca.csr";
  const std::string key = pki + "/private/" + role + "_ca.key";
  const RunResult request = run(
      {openssl, "req", "-new", "-key", key, "-subj", "/O=mwd/CN=mwd " + role + " CA", "-out", csr});
  if (request.status != 0) return "openssl req failed: " + request.err;
  return past_dates_error(
      run({openssl, "ca", "-config", ca_config(work), "-batch", "-notext", "-selfsign", "-keyfile",
           key, "-extensions", "ca_ext", "-startdate", "20200101000000Z", "-enddate",
           "20200102000000Z", "-in", csr, "-out", pki + "/" + role + "_ca.pem"}));
}

// Re-issues NAME's certificate (same key and subject, valid now) by the identity CA in pki as it
// is now: after ca(pki, "identity", ...), a certificate of the expired CA.
inline std::string reissue(const std::string& pki, const std::string& name,
                           const std::string& work) {
  std::filesystem::create_directories(work);
  const std::string openssl = on_path("openssl"), csr = work + "/" + name + "-now.csr";
  const RunResult request = run({openssl, "req", "-new", "-key", pki + "/" + name + "/key.pem",
                                 "-subj", "/CN=" + name, "-out", csr});
  if (request.status != 0) return "openssl req failed: " + request.err;
  const RunResult signed_cert =
      run({openssl, "x509", "-req", "-sha256", "-in", csr, "-CA", pki + "/identity_ca.pem",
           "-CAkey", pki + "/private/identity_ca.key", "-CAcreateserial", "-CAserial",
           work + "/now.srl", "-days", "30", "-out", pki + "/" + name + "/cert.pem"});
  return signed_cert.status == 0 ? "" : "openssl x509 -req failed: " + signed_cert.err;
}

}  // namespace expired

inline unsigned file_mode(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) return 0xFFFFu;
  return info.st_mode & 07777u;
}

}  // namespace mwd::test
