#include "compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <cstring>

namespace mwd::mcap::detail {

using core::Status;
using core::StatusCode;

Compressor::Compressor(Compression compression, int zstd_level)
    : compression_(compression), zstd_level_(zstd_level) {}

Compressor::~Compressor() {
  ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_ctx_));
}

Status Compressor::compress(const std::uint8_t* src, std::size_t n, const std::uint8_t** out,
                            std::size_t* out_size) {
  switch (compression_) {
    case Compression::kNone:
      *out = src;
      *out_size = n;
      return {};
    case Compression::kZstd: {
      if (zstd_ctx_ == nullptr) zstd_ctx_ = ZSTD_createCCtx();
      if (zstd_ctx_ == nullptr) return {StatusCode::kIoError, "zstd: cannot create a context"};
      const std::size_t bound = ZSTD_compressBound(n);
      std::uint8_t* dst = buffer_.reserve(bound);
      const std::size_t r =
          ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_ctx_), dst, bound, src, n, zstd_level_);
      if (ZSTD_isError(r) != 0U) {
        return {StatusCode::kIoError, std::string("zstd: ") + ZSTD_getErrorName(r)};
      }
      *out = dst;
      *out_size = r;
      return {};
    }
    case Compression::kLz4: {
      LZ4F_preferences_t prefs;
      std::memset(&prefs, 0, sizeof(prefs));
      prefs.frameInfo.contentSize = n;  // lets a reader size its buffer from the frame alone
      const std::size_t bound = LZ4F_compressFrameBound(n, &prefs);
      std::uint8_t* dst = buffer_.reserve(bound);
      const std::size_t r = LZ4F_compressFrame(dst, bound, src, n, &prefs);
      if (LZ4F_isError(r) != 0U) {
        return {StatusCode::kIoError, std::string("lz4: ") + LZ4F_getErrorName(r)};
      }
      *out = dst;
      *out_size = r;
      return {};
    }
  }
  return {StatusCode::kInvalidArgument, "unknown compression"};
}

Decompressor::Decompressor() = default;

Decompressor::~Decompressor() {
  ZSTD_freeDCtx(static_cast<ZSTD_DCtx*>(zstd_ctx_));
  if (lz4_ctx_ != nullptr) LZ4F_freeDecompressionContext(static_cast<LZ4F_dctx*>(lz4_ctx_));
}

Status Decompressor::decompress(const std::string& compression, const std::uint8_t* src,
                                std::size_t n, std::uint8_t* dst, std::size_t dst_size) {
  if (compression.empty()) {
    if (n != dst_size) {
      return {StatusCode::kParseError, "uncompressed chunk of " + std::to_string(n) +
                                           " bytes declares " + std::to_string(dst_size)};
    }
    if (n > 0) std::memcpy(dst, src, n);
    return {};
  }
  if (compression == "zstd") {
    if (zstd_ctx_ == nullptr) zstd_ctx_ = ZSTD_createDCtx();
    if (zstd_ctx_ == nullptr) return {StatusCode::kIoError, "zstd: cannot create a context"};
    const std::size_t r =
        ZSTD_decompressDCtx(static_cast<ZSTD_DCtx*>(zstd_ctx_), dst, dst_size, src, n);
    if (ZSTD_isError(r) != 0U) {
      return {StatusCode::kParseError, std::string("zstd: ") + ZSTD_getErrorName(r)};
    }
    if (r != dst_size) {
      return {StatusCode::kParseError,
              "zstd: " + std::to_string(r) + " bytes, chunk declares " + std::to_string(dst_size)};
    }
    return {};
  }
  if (compression == "lz4") {
    if (lz4_ctx_ == nullptr) {
      LZ4F_dctx* ctx = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)) != 0U) {
        return {StatusCode::kIoError, "lz4: cannot create a context"};
      }
      lz4_ctx_ = ctx;
    }
    auto* ctx = static_cast<LZ4F_dctx*>(lz4_ctx_);
    LZ4F_resetDecompressionContext(ctx);
    std::size_t in_pos = 0;
    std::size_t out_pos = 0;
    for (;;) {
      std::size_t in_size = n - in_pos;
      std::size_t out_size = dst_size - out_pos;
      const std::size_t r =
          LZ4F_decompress(ctx, dst + out_pos, &out_size, src + in_pos, &in_size, nullptr);
      if (LZ4F_isError(r) != 0U) {
        return {StatusCode::kParseError, std::string("lz4: ") + LZ4F_getErrorName(r)};
      }
      in_pos += in_size;
      out_pos += out_size;
      if (r == 0) break;  // frame complete
      if (in_size == 0 && out_size == 0) {
        return {StatusCode::kParseError, "lz4: frame ends early or holds more than declared"};
      }
    }
    if (out_pos != dst_size) {
      return {StatusCode::kParseError, "lz4: " + std::to_string(out_pos) +
                                           " bytes, chunk declares " + std::to_string(dst_size)};
    }
    return {};
  }
  return {StatusCode::kParseError, "unknown compression '" + compression + "'"};
}

}  // namespace mwd::mcap::detail
