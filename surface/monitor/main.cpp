// mwd-monitor: the legacy host's side of the serial line. Reads the line, decodes 7-byte
// frames (resynchronising on the header after any corruption) and prints them live.
#include <fcntl.h>
#include <pty.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "mwd/core/legacy_frame.hpp"
#include "mwd/runtime/clock.hpp"
#include "mwd/runtime/yaml_config.hpp"
#include "mwd/serial/serial_config.hpp"
#include "mwd/serial/serial_config_yaml.hpp"
#include "mwd/serial/serial_flags.hpp"
#include "mwd/serial/serial_port.hpp"
#include "mwd/service/service_app.hpp"

namespace {

constexpr const char* kDescription = R"(Reads legacy 7-byte frames from a serial line and prints
each one: a line "frame N: inc X deg  az Y deg  tf Z deg", or with --csv the columns
frame,t_received_ns,inc_deg,azi_deg,tf_deg. --stats prints the decoder's counts on exit, to
stderr. Config file: log_level, and a serial section (device, baud, data_bits, parity,
stop_bits, header); flags override it. With --pty-link PATH instead of a device, the monitor
makes a pseudo-terminal pair, reads its master end and links PATH to the slave end for the
gateway to open as its serial device (the link is removed on exit; the line survives the
gateway closing and reopening it).)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::service::kExitOk, "SIGINT/SIGTERM, --count reached or --seconds over"},
    {mwd::service::kExitFailure, "the line failed"},
    {mwd::service::kExitUnavailable, "the serial device or the pseudo-terminal"},
    {mwd::service::kExitIncomplete, "--seconds ran out before --count frames"}};

// A pseudo-terminal the monitor owns: the slave stays open here as long as the monitor runs, so
// the master never reads a hang-up when the writer on the slave side closes or restarts.
class OwnedPty {
 public:
  OwnedPty() = default;
  OwnedPty(const OwnedPty&) = delete;
  OwnedPty& operator=(const OwnedPty&) = delete;
  ~OwnedPty() {
    if (!link_.empty()) {
      // Only our own link: another monitor may have replaced it meanwhile.
      char target[512] = {};
      const ssize_t size = ::readlink(link_.c_str(), target, sizeof target - 1);
      if (size > 0 && slave_path_ == std::string(target, static_cast<std::size_t>(size))) {
        ::unlink(link_.c_str());
      }
    }
    if (slave_fd_ >= 0) ::close(slave_fd_);
  }

  // Makes the pair (raw mode) and the link; returns the master descriptor for the caller to own.
  mwd::core::Result<int> open(const std::string& link) {
    int master = -1;
    char name[256] = {};
    if (::openpty(&master, &slave_fd_, name, nullptr, nullptr) != 0) {
      return mwd::core::Status{
          mwd::core::StatusCode::kIoError,
          std::string("cannot make a pseudo-terminal: ") + std::strerror(errno)};
    }
    slave_path_ = name;
    ::fcntl(master, F_SETFD, FD_CLOEXEC);
    ::fcntl(slave_fd_, F_SETFD, FD_CLOEXEC);
    termios tio{};
    if (::tcgetattr(slave_fd_, &tio) == 0) {
      ::cfmakeraw(&tio);
      ::tcsetattr(slave_fd_, TCSANOW, &tio);
    }
    struct stat info {};
    if (::lstat(link.c_str(), &info) == 0) {
      if (!S_ISLNK(info.st_mode)) {
        ::close(master);
        return mwd::core::Status{mwd::core::StatusCode::kInvalidArgument,
                                 "--pty-link " + link + " exists and is not a symbolic link"};
      }
      ::unlink(link.c_str());  // a stale link from an earlier run
    }
    if (::symlink(name, link.c_str()) != 0) {
      const int error = errno;
      ::close(master);
      return mwd::core::Status{mwd::core::StatusCode::kIoError,
                               "cannot create --pty-link " + link + ": " + std::strerror(error)};
    }
    link_ = link;
    return master;
  }
  const std::string& slave_path() const { return slave_path_; }

 private:
  int slave_fd_ = -1;
  std::string slave_path_;
  std::string link_;
};

void print_stats(const mwd::core::LegacyFrameDecoder& decoder) {
  const mwd::core::LegacyDecoderStats& s = decoder.stats();
  std::fprintf(stderr,
               "frames=%llu bad_bytes=%llu non_bcd_digits=%llu rejected=%llu truncated=%llu "
               "out_of_range=%llu rejected_bytes=%llu pending_bytes=%zu\n",
               static_cast<unsigned long long>(s.frames),
               static_cast<unsigned long long>(s.bad_bytes),
               static_cast<unsigned long long>(s.non_bcd_digits),
               static_cast<unsigned long long>(s.rejected_frames),
               static_cast<unsigned long long>(s.truncated_frames),
               static_cast<unsigned long long>(s.out_of_range),
               static_cast<unsigned long long>(s.rejected_bytes), decoder.pending_bytes());
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::ServiceApp service_app{"mwd-monitor", kDescription, kNotes};
  CLI::App& app = service_app.cli();
  const auto fail = [&service_app](const std::string& message, int code = service::kExitUsage) {
    return service_app.fail(code, message);
  };
  runtime::ShutdownSignal& shutdown = service_app.shutdown();
  std::string pty_link;
  std::optional<std::string> header;
  std::optional<std::uint64_t> count;
  std::optional<double> seconds;
  bool csv = false;
  bool stats = false;
  serial::SerialLineFlags line_flags;
  CLI::Option* device_option = serial::add_serial_line_flags(app, line_flags);
  app.add_option("--pty-link", pty_link,
                 "make a pseudo-terminal and link this path to its slave end, for the gateway")
      ->excludes(device_option);
  app.add_option("--header", header, "frame header byte (default 0xFF)");
  app.add_flag("--csv", csv, "CSV: frame,t_received_ns,inc_deg,azi_deg,tf_deg");
  app.add_option("--count", count, "exit after N frames")->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "exit after S seconds")->check(CLI::PositiveNumber);
  app.add_flag("--stats", stats, "print the decoder's counts to stderr on exit");
  if (auto code = service_app.parse(argc, argv)) return *code;

  serial::SerialPortConfig line;
  std::string level = "warn";
  std::string header_text = serial::header_byte_text(core::kDefaultLegacyHeader);
  const std::string& config_path = service_app.config_path();
  if (auto s = service_app.load_config([&](const YAML::Node& root) -> core::Status {
        if (!root.IsDefined() || root.IsNull()) return {};
        if (!root.IsMap()) {
          return {core::StatusCode::kInvalidArgument,
                  config_path + ": the config must be a map of sections"};
        }
        for (core::Status st :
             {runtime::reject_unknown_keys(root, {"log_level", "serial"}, config_path),
              runtime::read_optional(root, "log_level", level, config_path)}) {
          if (!st.ok()) return st;
        }
        const YAML::Node section = root["serial"];
        if (!section) return {};
        const std::string where = config_path + ".serial";
        std::vector<std::string> known = serial::serial_port_keys();
        known.push_back("header");
        for (core::Status st : {runtime::reject_unknown_keys(section, known, where),
                                serial::read_serial_port_config(section, line, where),
                                runtime::read_optional(section, "header", header_text, where)}) {
          if (!st.ok()) return st;
        }
        return {};
      });
      !s.ok()) {
    return fail(s.message());
  }
  if (auto s = serial::apply_serial_line_flags(line_flags, line); !s.ok()) {
    return fail(s.message());
  }
  if (header) header_text = *header;
  const auto header_byte = serial::parse_header_byte(header_text);
  if (!header_byte.ok()) return fail("header: " + header_byte.status().message());
  if (!core::is_valid_legacy_header(*header_byte)) {
    return fail("header " + serial::header_byte_text(*header_byte) +
                " is a valid BCD byte; a legacy header needs a nibble above 9");
  }
  if (line.device.empty() && pty_link.empty()) {
    return fail("no serial device: give --device, serial.device or --pty-link");
  }

  auto logger = service_app.make_logger(level);
  if (!logger.ok()) return fail(logger.status().message());

  OwnedPty pty;
  std::optional<serial::SerialPort> opened;
  if (!pty_link.empty()) {
    auto master = pty.open(pty_link);
    if (!master.ok()) {
      return fail(master.status().message(), service::exit_code_for_open(master.status()));
    }
    serial::SerialPortConfig master_line = line;
    master_line.device = "pty master of " + pty.slave_path();
    auto port = serial::SerialPort::adopt(*master, master_line);
    if (!port.ok()) return fail(port.status().message(), service::kExitUnavailable);
    opened.emplace(std::move(port).value());
    (*logger)->info("reading pseudo-terminal {} (linked from {}), header {}", pty.slave_path(),
                    pty_link, serial::header_byte_text(*header_byte));
  } else {
    auto port = serial::SerialPort::open(line);
    if (!port.ok()) {
      return fail(port.status().message(), service::exit_code_for_open(port.status()));
    }
    opened.emplace(std::move(port).value());
    (*logger)->info("reading {} at {} {}, header {}", line.device, line.baud,
                    serial::framing_name(line), serial::header_byte_text(*header_byte));
  }
  serial::SerialPort& port = *opened;

  if (csv) {
    std::printf("frame,t_received_ns,inc_deg,azi_deg,tf_deg\n");
    std::fflush(stdout);
  }
  core::LegacyFrameDecoder decoder(*header_byte);
  std::vector<core::LegacyFrameValues> frames;
  std::uint64_t printed = 0;
  const auto start = std::chrono::steady_clock::now();
  const std::optional<std::chrono::steady_clock::time_point> deadline =
      seconds ? std::optional(start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::duration<double>(*seconds)))
              : std::nullopt;
  int exit_code = service::kExitOk;
  std::uint8_t buffer[512];
  while (!shutdown.wait_for(std::chrono::milliseconds(0))) {
    std::chrono::milliseconds timeout{100};
    if (deadline) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= *deadline) {
        if (count && printed < *count) exit_code = service::kExitIncomplete;
        break;
      }
      timeout = std::min(timeout, std::chrono::duration_cast<std::chrono::milliseconds>(
                                      *deadline - now + std::chrono::milliseconds(1)));
    }
    const auto got = port.read(buffer, sizeof buffer, timeout);
    if (!got.ok()) {
      exit_code = fail(got.status().message(), service::kExitFailure);
      break;
    }
    if (*got == 0) continue;
    const std::int64_t t_received_ns = runtime::wall_clock_ns();
    frames.clear();
    decoder.push(buffer, *got, frames);
    for (const core::LegacyFrameValues& frame : frames) {
      ++printed;
      if (csv) {
        std::printf("%llu,%lld,%.1f,%.1f,%.1f\n", static_cast<unsigned long long>(printed),
                    static_cast<long long>(t_received_ns), frame.inclination_deg, frame.azimuth_deg,
                    frame.toolface_deg);
      } else {
        std::printf("frame %llu: inc %5.1f deg  az %5.1f deg  tf %5.1f deg\n",
                    static_cast<unsigned long long>(printed), frame.inclination_deg,
                    frame.azimuth_deg, frame.toolface_deg);
      }
      if (count && printed >= *count) break;
    }
    std::fflush(stdout);
    if (count && printed >= *count) break;
  }
  if (shutdown.stop_requested()) {
    (*logger)->info("signal {}: stopping after {} frames", shutdown.signal_number(), printed);
  }
  if (stats) print_stats(decoder);
  return exit_code;
}
