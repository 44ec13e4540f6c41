#pragma once
// The bytes a Reader reads: a file mapped read-only, or a buffer in memory that the caller owns
// (and keeps unchanged while it is read). Either way the reader sees one contiguous span.
//
// What can fail: map() returns kIoError (the file cannot be opened, is not a regular file, or
// cannot be mapped), with the path and errno's text.

#include <cstddef>
#include <cstdint>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::mcap::detail {

class ReadableBytes {
 public:
  ReadableBytes() = default;
  ReadableBytes(const ReadableBytes&) = delete;
  ReadableBytes& operator=(const ReadableBytes&) = delete;
  ~ReadableBytes();

  core::Status map(const std::string& path);
  void view(const std::uint8_t* data, std::size_t size);

  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
};

}  // namespace mwd::mcap::detail
