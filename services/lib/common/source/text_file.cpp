#include "mwd/common/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mwd::common {

core::Result<std::string> read_text_file(const std::string& path, const std::string& what) {
  const auto io_error = [&](const char* verb, int error) {
    return core::Status{core::StatusCode::kIoError, std::string("cannot ") + verb + " " + what +
                                                        " '" + path + "': " + std::strerror(error)};
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return io_error("open", errno);
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;  // EISDIR for a directory lands here
      ::close(fd);
      return io_error("read", error);
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

}  // namespace mwd::common
