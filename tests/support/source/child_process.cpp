// ChildProcess: a long-running child. Piped output is read whenever the test looks at it or
// waits, so a chatty child never blocks on a full pipe while the test waits for it to exit.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "mwd/test/process.hpp"
#include "spawn.hpp"

namespace mwd::test {

ChildProcess::ChildProcess(const std::vector<std::string>& argv) : piped_(true) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) return;
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return;
  }
  const int null_in = open("/dev/null", O_RDONLY | O_CLOEXEC);
  pid_ = detail::spawn(argv, null_in, out_pipe[1], err_pipe[1],
                       {null_in, out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]});
  if (null_in >= 0) close(null_in);
  close(out_pipe[1]);
  close(err_pipe[1]);
  out_fd_ = out_pipe[0];
  err_fd_ = err_pipe[0];
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& stdout_path,
                           const std::string& stderr_path)
    : stdout_path_(stdout_path), stderr_path_(stderr_path) {
  const int out = open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const int err = open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const int null_in = open("/dev/null", O_RDONLY | O_CLOEXEC);
  pid_ = detail::spawn(argv, null_in, out, err, {null_in, out, err});
  for (const int fd : {out, err, null_in}) {
    if (fd >= 0) close(fd);
  }
}

ChildProcess::~ChildProcess() {
  if (running()) {
    kill(pid_, SIGKILL);
    wait_for_exit(std::chrono::seconds(5));
  }
  if (out_fd_ >= 0) close(out_fd_);
  if (err_fd_ >= 0) close(err_fd_);
}

bool ChildProcess::running() {
  if (pid_ <= 0 || exit_code_) return false;
  poll_exit();
  return !exit_code_.has_value();
}

void ChildProcess::send(int signal_number) {
  if (running()) kill(pid_, signal_number);
}

std::optional<int> ChildProcess::wait_for_exit(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!exit_code_ && pid_ > 0) {
    poll_exit();
    if (exit_code_ || std::chrono::steady_clock::now() > deadline) break;
    if (!pump(20)) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (exit_code_) {
    while (pump(0)) {
    }
  }
  return exit_code_;
}

std::optional<int> ChildProcess::stop(std::chrono::milliseconds timeout) {
  send(SIGTERM);
  return wait_for_exit(timeout);
}

bool ChildProcess::wait_for_output(const std::string& needle, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (out().find(needle) == std::string::npos) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    if (!piped_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } else if (!pump(static_cast<int>(left.count()))) {
      if (!running()) break;  // it exited and said all it will say
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // closed pipes poll at once
    }
  }
  return out().find(needle) != std::string::npos;
}

std::string ChildProcess::out() {
  if (!piped_) return read_file(stdout_path_);
  while (pump(0)) {
  }
  return out_;
}

std::string ChildProcess::err() {
  if (!piped_) return read_file(stderr_path_);
  while (pump(0)) {
  }
  return err_;
}

std::string ChildProcess::read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void ChildProcess::poll_exit() {
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) == pid_) exit_code_ = detail::exit_status_of(status);
}

bool ChildProcess::pump(int timeout_ms) {
  if (!piped_ || out_fd_ < 0) return false;
  pollfd fds[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
  if (poll(fds, 2, timeout_ms) <= 0) return false;
  bool got_any = false;
  for (int i = 0; i < 2; ++i) {
    if (fds[i].revents & (POLLIN | POLLHUP)) {
      char buffer[4096];
      const ssize_t got = read(fds[i].fd, buffer, sizeof buffer);
      if (got > 0) {
        (i == 0 ? out_ : err_).append(buffer, static_cast<std::size_t>(got));
        got_any = true;
      }
    }
  }
  return got_any;
}

}  // namespace mwd::test
