#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

namespace mwd::bench {

core::Result<std::unique_ptr<ChildProcess>> ChildProcess::start(
    std::string name, const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) return core::Status{core::StatusCode::kInvalidArgument, "empty command"};
  if (::access(argv[0].c_str(), X_OK) != 0) {
    return core::Status{core::StatusCode::kIoError, "cannot execute " + argv[0] + ": " +
                                                        std::strerror(errno) +
                                                        " (build it, or pass --bin-dir)"};
  }
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  const int log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    return core::Status{core::StatusCode::kIoError,
                        "cannot write " + log_path + ": " + std::strerror(errno)};
  }
  // exec failing writes errno here; a successful exec closes it (O_CLOEXEC) with nothing said.
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    ::close(log_fd);
    return core::Status{core::StatusCode::kIoError, std::string("pipe: ") + std::strerror(errno)};
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(log_fd);
    ::close(report[0]);
    ::close(report[1]);
    return core::Status{core::StatusCode::kIoError, std::string("fork: ") + std::strerror(error)};
  }
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the tool died before prctl took effect
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    ::dup2(log_fd, 1);
    ::dup2(log_fd, 2);
    ::execv(args[0], args.data());
    const int error = errno;
    (void)!::write(report[1], &error, sizeof error);
    ::_exit(127);
  }
  ::close(log_fd);
  ::close(report[1]);
  int exec_error = 0;
  ssize_t got = 0;
  do {
    got = ::read(report[0], &exec_error, sizeof exec_error);
  } while (got < 0 && errno == EINTR);
  ::close(report[0]);
  auto child = std::unique_ptr<ChildProcess>(new ChildProcess(std::move(name), pid, log_path));
  if (got == static_cast<ssize_t>(sizeof exec_error)) {
    (void)child->stop(std::chrono::milliseconds(1000));
    return core::Status{core::StatusCode::kIoError,
                        "cannot execute " + argv[0] + ": " + std::strerror(exec_error)};
  }
  return child;
}

ChildProcess::~ChildProcess() {
  if (running()) (void)stop();
}

std::optional<int> ChildProcess::exit_status() {
  if (status_) return status_;
  int status = 0;
  const pid_t done = ::waitpid(pid_, &status, WNOHANG);
  if (done == pid_) {
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  } else if (done < 0 && errno == ECHILD) {
    status_ = -1;  // reaped elsewhere; it is gone either way
  }
  return status_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!running()) return *status_;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (running()) {
    killed_ = true;
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return *status_;
}

std::string ChildProcess::log_tail(std::size_t max_bytes) const {
  std::ifstream in(log_path_);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  return all.size() <= max_bytes ? all : "..." + all.substr(all.size() - max_bytes);
}

core::Result<ProcessMemory> read_process_memory(pid_t pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/status";
  std::ifstream in(path);
  if (!in) return core::Status{core::StatusCode::kIoError, "cannot read " + path};
  ProcessMemory memory;
  bool rss = false;
  bool hwm = false;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    std::int64_t value = 0;
    if (!(fields >> key >> value)) continue;
    if (key == "VmRSS:") {
      memory.rss_kib = value;
      rss = true;
    } else if (key == "VmHWM:") {
      memory.hwm_kib = value;
      hwm = true;
    }
  }
  if (!rss || !hwm) {
    return core::Status{core::StatusCode::kIoError, path + " has no VmRSS/VmHWM (a zombie?)"};
  }
  return memory;
}

core::Result<double> read_process_cpu_seconds(pid_t pid) {
  const std::string path = "/proc/" + std::to_string(pid) + "/stat";
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    return core::Status{core::StatusCode::kIoError, "cannot read " + path};
  }
  // The command name in parentheses may hold spaces: the fields after it start past the last ')'.
  const auto close = line.rfind(')');
  if (close == std::string::npos) {
    return core::Status{core::StatusCode::kIoError, path + " has no command field"};
  }
  std::istringstream fields(line.substr(close + 1));
  // Fields 3 (state) to 13 come before utime (14) and stime (15).
  std::string skipped;
  for (int field = 3; field <= 13; ++field) fields >> skipped;
  std::uint64_t user_ticks = 0, system_ticks = 0;
  if (!(fields >> user_ticks >> system_ticks)) {
    return core::Status{core::StatusCode::kIoError, path + " has no utime/stime fields"};
  }
  static const long ticks_per_second = ::sysconf(_SC_CLK_TCK);
  return static_cast<double>(user_ticks + system_ticks) / static_cast<double>(ticks_per_second);
}

}  // namespace mwd::bench
