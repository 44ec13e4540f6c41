#pragma once
// Chunk compression: zstd and the LZ4 frame format, with contexts and buffers reused from chunk
// to chunk. What can fail: compress (kIoError when the library reports an error), decompress
// (kParseError: an unknown compression name, data that does not decompress, or a size other than
// the one the chunk declares).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "mwd/core/status.hpp"
#include "mwd/mcap/mcap_types.hpp"

namespace mwd::mcap::detail {

// An uninitialised byte buffer that only grows (std::vector would zero-fill on every resize).
class ByteBuffer {
 public:
  std::uint8_t* reserve(std::size_t n) {
    if (n > capacity_) {
      data_.reset(new std::uint8_t[n]);
      capacity_ = n;
    }
    return data_.get();
  }
  std::uint8_t* data() { return data_.get(); }
  const std::uint8_t* data() const { return data_.get(); }

 private:
  std::unique_ptr<std::uint8_t[]> data_;
  std::size_t capacity_ = 0;
};

class Compressor {
 public:
  Compressor(Compression compression, int zstd_level);
  ~Compressor();
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;

  // Compresses n bytes; on success *out points to *out_size bytes valid until the next call.
  // kNone hands back the input itself.
  core::Status compress(const std::uint8_t* src, std::size_t n, const std::uint8_t** out,
                        std::size_t* out_size);

 private:
  Compression compression_;
  int zstd_level_;
  void* zstd_ctx_ = nullptr;
  ByteBuffer buffer_;
};

class Decompressor {
 public:
  Decompressor();
  ~Decompressor();
  Decompressor(const Decompressor&) = delete;
  Decompressor& operator=(const Decompressor&) = delete;

  // Decompresses src (compression as named in the Chunk record) into exactly dst_size bytes.
  core::Status decompress(const std::string& compression, const std::uint8_t* src, std::size_t n,
                          std::uint8_t* dst, std::size_t dst_size);

 private:
  void* zstd_ctx_ = nullptr;
  void* lz4_ctx_ = nullptr;
};

}  // namespace mwd::mcap::detail
