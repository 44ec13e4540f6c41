#pragma once
// The project's executables as real child processes, for tests: run_process runs one to
// completion (stdin fed, stdout and stderr captured); ChildProcess starts one that keeps running
// while the test talks to it, with its output captured through pipes or appended to files.
//
// Every child starts with stdin from /dev/null (run_process: the given text) and every signal
// unblocked (the test runner may block some; a blocked mask survives exec), so SIGINT and SIGTERM
// reach it as they reach a service. An executable that cannot be started exits 127.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace mwd::test {

struct ProcessResult {
  int exit_code = -1;  // -1 when it did not exit normally (signal)
  std::string out;
  std::string err;
};

// argv[0] is a path. Gives up on a child that writes nothing for 30 s (exit_code then tells).
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& stdin_text = {});

class ChildProcess {
 public:
  // Output captured through pipes: out() and err() are what came so far.
  explicit ChildProcess(const std::vector<std::string>& argv);
  // Output appended to the two files (kept for a failing test): out() and err() read them.
  ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
               const std::string& stderr_path);
  ~ChildProcess();  // SIGKILL if still running, then reaped
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  bool running();
  void send(int signal_number);

  // The exit status (128 + signal when killed), or nothing when it did not exit in time.
  std::optional<int> wait_for_exit(std::chrono::milliseconds timeout);
  // SIGTERM, then the exit status (nothing if it did not stop within the timeout).
  std::optional<int> stop(std::chrono::milliseconds timeout = std::chrono::seconds(15));

  // Whether stdout contains `needle` within the timeout.
  bool wait_for_output(const std::string& needle, std::chrono::milliseconds timeout);

  std::string out();
  std::string err();

  static std::string read_file(const std::string& path);

 private:
  void poll_exit();
  // Reads what the pipes hold within timeout_ms; false when nothing came (or output goes to files).
  bool pump(int timeout_ms);

  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  bool piped_ = false;
  int out_fd_ = -1;
  int err_fd_ = -1;
  std::string out_;  // piped output so far
  std::string err_;
  std::string stdout_path_;  // or the files it goes to
  std::string stderr_path_;
};

// Polls a condition until it holds or the timeout passes; returns whether it held.
template <typename Condition>
bool eventually(Condition condition, std::chrono::milliseconds timeout,
                std::chrono::milliseconds period = std::chrono::milliseconds(50)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (condition()) return true;
    std::this_thread::sleep_for(period);
  }
  return condition();
}

}  // namespace mwd::test
