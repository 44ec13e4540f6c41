#include "mwd/test/small_fs.hpp"

#include <fcntl.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace mwd::test {
namespace {

constexpr const char* kFiller = ".filler";

}  // namespace

SmallFs::SmallFs(std::uint64_t size_bytes, const std::string& prefix)
    : dir_(prefix), size_bytes_(size_bytes) {
  const std::string options = "size=" + std::to_string(size_bytes) + ",mode=0755";
  if (::mount("tmpfs", dir_.path().c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) != 0) {
    error_ = "cannot mount a " + std::to_string(size_bytes) + "-byte tmpfs on " + dir_.path() +
             ": " + std::strerror(errno) + " (the full-disk tests need root, as CI runs them)";
    return;
  }
  mounted_ = true;
}

SmallFs::~SmallFs() {
  if (mounted_) ::umount2(dir_.path().c_str(), MNT_DETACH);
}

std::uint64_t SmallFs::fill() {
  const int fd = ::open(file(kFiller).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return 0;
  std::uint64_t written = 0;
  // Large writes first, then page by page, then byte by byte: nothing left at all.
  std::vector<char> block(1 << 16, 'f');
  for (std::size_t size : {std::size_t{1} << 16, std::size_t{4096}, std::size_t{1}}) {
    for (;;) {
      const ssize_t n = ::write(fd, block.data(), size);
      if (n <= 0) break;
      written += static_cast<std::uint64_t>(n);
    }
  }
  ::close(fd);
  return written;
}

void SmallFs::free_space() {
  ::unlink(file(kFiller).c_str());
}

std::uint64_t SmallFs::available_bytes() const {
  struct statvfs st {};
  if (::statvfs(path().c_str(), &st) != 0) return 0;
  return static_cast<std::uint64_t>(st.f_bavail) * st.f_frsize;
}

bool SmallFs::remount_read_only() {
  const std::string options = "size=" + std::to_string(size_bytes_);
  return ::mount("tmpfs", path().c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY | MS_NOSUID | MS_NODEV,
                 options.c_str()) == 0;
}

}  // namespace mwd::test
