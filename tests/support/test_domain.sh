# Sourced by the shell tests: take_test_domain FIRST LAST sets `test_domain` to a DDS domain id
# of [FIRST, LAST] that no other test process holds, with the lock that the C++ tests take
# (tests/support/include/mwd/test/test_domain.hpp): flock(1) on
# ${TMPDIR:-/tmp}/mwd-test-domain-<id>.lock, held by descriptor `test_domain_fd` of this shell
# (and so by the services it starts) until they all end. Returns 1 when every id is held.
take_test_domain() {
  local first="$1" last="$2" count id n
  count=$((last - first + 1))
  for ((n = 0; n < count; n++)); do
    id=$((first + ($$ + n) % count))
    exec {test_domain_fd}>"${TMPDIR:-/tmp}/mwd-test-domain-$id.lock" || continue
    if flock -n "$test_domain_fd"; then
      test_domain=$id
      return 0
    fi
    exec {test_domain_fd}>&-
  done
  return 1
}
