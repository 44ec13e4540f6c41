#include "mwd/test/test_domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace mwd::test {
namespace {

std::string lock_path(int id) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = (tmp != nullptr && *tmp != '\0') ? tmp : "/tmp";
  return dir + "/mwd-test-domain-" + std::to_string(id) + ".lock";
}

}  // namespace

TestDomain::TestDomain(int first, int last) {
  const int count = last - first + 1;
  if (count <= 0) {
    error_ = "no domain id in [" + std::to_string(first) + ", " + std::to_string(last) + "]";
    return;
  }
  const int start = static_cast<int>(getpid() % count);
  std::string last_failure;
  for (int n = 0; n < count; ++n) {
    const int id = first + (start + n) % count;
    const std::string path = lock_path(id);
    // Close-on-exec: the services a test starts do not hold its domain's lock.
    const int fd = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) {
      last_failure = "cannot open " + path + ": " + std::strerror(errno);
      continue;
    }
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) {
      id_ = id;
      lock_fd_ = fd;
      return;
    }
    close(fd);
  }
  error_ = "every DDS domain id of [" + std::to_string(first) + ", " + std::to_string(last) +
           "] is held by another test process" +
           (last_failure.empty() ? std::string() : " (" + last_failure + ")");
}

TestDomain::~TestDomain() {
  if (lock_fd_ >= 0) close(lock_fd_);  // drops the lock; the file stays for the next test
}

}  // namespace mwd::test
