#include "mwd/common/calibration_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "mwd/common/calibration_json.hpp"
#include "mwd/common/text_file.hpp"

namespace mwd::common {
namespace {

using core::Status;
using core::StatusCode;

Status io_error(const std::string& what, const std::string& path, int error) {
  return {StatusCode::kIoError, what + " '" + path + "': " + std::strerror(error)};
}

// The directory holding path, for the temp file (rename is atomic only within a filesystem).
std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

bool write_all(int fd, const std::string& data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

core::Result<core::MagCalibration> load_calibration_file(const std::string& path) {
  auto text = read_text_file(path, "calibration file");
  if (!text.ok()) return text.status();

  auto calibration = mag_calibration_from_json(*text);
  if (!calibration.ok()) {
    return Status{calibration.status().code(), "'" + path + "': " + calibration.status().message()};
  }
  return calibration;
}

core::Status save_calibration_file(const std::string& path,
                                   const core::MagCalibration& calibration) {
  // Write a temp file beside the target and rename it over: a reader sees the old file or
  // the new one, never half of one, even if we are killed mid-write.
  std::string temp = path + ".XXXXXX";
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) return io_error("cannot create temporary file for", path, errno);
  auto fail = [&](const char* what) {
    const int error = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    return io_error(what, path, error);
  };
  // mkstemp makes it 0600; a calibration is not secret and other services read it.
  if (::fchmod(fd, 0644) != 0) return fail("cannot set permissions of");
  if (!write_all(fd, to_json(calibration))) return fail("cannot write");
  if (::fsync(fd) != 0) return fail("cannot flush");
  if (::close(fd) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    return io_error("cannot close", path, error);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(temp.c_str());
    return io_error("cannot replace", path, error);
  }
  // Make the rename itself durable; failing here leaves a good file, so it is not an error.
  const int dir = ::open(directory_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return Status::ok_status();
}

}  // namespace mwd::common
