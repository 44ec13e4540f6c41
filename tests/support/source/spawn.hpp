#pragma once
// Starts argv[0] (a path) with the given descriptors as its stdin, stdout and stderr and every
// signal unblocked; the child closes `close_in_child` first. Returns the pid, or -1 when fork
// fails. A child whose exec fails exits 127.

#include <sys/types.h>

#include <string>
#include <vector>

namespace mwd::test::detail {

pid_t spawn(const std::vector<std::string>& argv, int stdin_fd, int stdout_fd, int stderr_fd,
            const std::vector<int>& close_in_child);

// The exit status as the tests read it: the code, or 128 + the signal that ended it.
int exit_status_of(int wait_status);

}  // namespace mwd::test::detail
