#pragma once
// A DDS domain id that no other test process on this host holds. Tests run in parallel (ctest
// -j2) and a rig test's gateway logs every tool on its domain: two tests on one domain log each
// other's attitudes (seen: a capture test's log store held 962 attitudes of its 50). A domain
// drawn from the pid collided about once in a hundred pairs; a lock per domain cannot.
//
// The lock is flock(2) on <temporary directory>/mwd-test-domain-<id>.lock, held while the object
// lives and dropped by the kernel when the process dies, even by SIGKILL. Shell tests take the
// same locks with flock(1) (tests/support/test_domain.sh).

#include <string>

namespace mwd::test {

class TestDomain {
 public:
  // The first free id of [first, last], from a start spread by the pid; -1 (with error()) when
  // every one is held.
  TestDomain(int first, int last);
  ~TestDomain();
  TestDomain(const TestDomain&) = delete;
  TestDomain& operator=(const TestDomain&) = delete;

  int id() const { return id_; }
  const std::string& error() const { return error_; }

 private:
  int id_ = -1;
  int lock_fd_ = -1;
  std::string error_;
};

}  // namespace mwd::test
