#pragma once
// A small real file system for full-disk tests: a tmpfs of a given size mounted on a fresh
// directory (root only; CI runs as root), filled to the last page by a filler file and freed by
// deleting it. A mount that fails is a test failure with the reason (error()), never a skip:
// a full disk that cannot be made is a test that did not run.

#include <cstdint>
#include <optional>
#include <string>

#include "mwd/test/temp_dir.hpp"

namespace mwd::test {

class SmallFs {
 public:
  explicit SmallFs(std::uint64_t size_bytes, const std::string& prefix = "mwd-small-fs");
  ~SmallFs();  // unmounts (lazily, so an open file does not keep it) and removes the directory
  SmallFs(const SmallFs&) = delete;
  SmallFs& operator=(const SmallFs&) = delete;

  bool ok() const { return mounted_; }
  const std::string& error() const { return error_; }
  const std::string& path() const { return dir_.path(); }
  std::string file(const std::string& name) const { return dir_.file(name); }

  // Writes the filler until the file system refuses a byte (ENOSPC); returns the bytes written.
  std::uint64_t fill();
  // Deletes the filler: the space is back.
  void free_space();
  std::uint64_t available_bytes() const;
  // Remounts read-only (the tmpfs keeps its files): EROFS for everyone, root included.
  bool remount_read_only();

 private:
  TempDir dir_;
  bool mounted_ = false;
  std::string error_;
  std::uint64_t size_bytes_ = 0;
};

}  // namespace mwd::test
