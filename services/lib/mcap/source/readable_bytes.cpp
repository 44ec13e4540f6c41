#include "readable_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace mwd::mcap::detail {

using core::Status;
using core::StatusCode;

ReadableBytes::~ReadableBytes() {
  if (mapped_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

Status ReadableBytes::map(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {StatusCode::kIoError, "cannot open " + path + ": " + std::strerror(errno)};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return {StatusCode::kIoError, "cannot stat " + path + ": " + std::strerror(e)};
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return {StatusCode::kIoError, path + " is not a regular file"};
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      const int e = errno;
      ::close(fd);
      return {StatusCode::kIoError, "cannot map " + path + ": " + std::strerror(e)};
    }
    ::madvise(p, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const std::uint8_t*>(p);
    mapped_ = true;
  }
  ::close(fd);
  return {};
}

void ReadableBytes::view(const std::uint8_t* data, std::size_t size) {
  data_ = data;
  size_ = size;
}

}  // namespace mwd::mcap::detail
