#include "reader_impl.hpp"

#include <algorithm>
#include <new>

#include "mwd/base/crc32.hpp"
#include "record_layout.hpp"

namespace mwd::mcap {

using core::Status;
using core::StatusCode;
using detail::Cursor;
using detail::hex2;
using detail::hex8;

namespace {

// A chunk that declares more than this is damaged, not large: refusing it keeps a flipped bit in
// a size field from asking for terabytes.
constexpr std::uint64_t kMaxUncompressedChunk = 4ULL << 30;
// A compressed chunk is believed to expand at most this much before its buffer is allocated
// (zstd and lz4 reach ~1000x only on runs of one byte), or to this size whatever it holds: a
// damaged or hostile size field must not make the reader allocate gigabytes.
constexpr std::uint64_t kMaxExpansion = 1024;
constexpr std::uint64_t kAlwaysAllowedChunk = 64ULL << 20;

}  // namespace

bool Reader::Impl::locate(ChunkRef& c) {
  if (c.located) return !c.bad;
  c.located = true;
  const std::uint8_t* base = file.data();
  const std::uint64_t size = file.size();
  const std::string where = "chunk at offset " + std::to_string(c.offset);
  if (c.offset > size || size - c.offset < detail::kRecordPrefix ||
      base[c.offset] != detail::kOpChunk) {
    problem(where + ": no chunk record there (index points outside the data); skipped");
    c.bad = true;
    return false;
  }
  const std::uint64_t length = detail::record_content_length(base + c.offset);
  if (length > size - c.offset - detail::kRecordPrefix) {
    problem(where + ": record runs past the end of the file; skipped");
    c.bad = true;
    return false;
  }
  Cursor cur(base + c.offset + detail::kRecordPrefix, length);
  c.start_time = cur.u64();
  c.end_time = cur.u64();
  c.uncompressed_size = cur.u64();
  c.crc = cur.u32();
  c.compression = cur.string();
  c.data_size = cur.u64();
  const std::uint8_t* data = cur.span(c.data_size);
  if (!cur.ok() || data == nullptr) {
    problem(where + ": malformed chunk header; skipped");
    c.bad = true;
    return false;
  }
  c.data_offset = static_cast<std::uint64_t>(data - base);
  return true;
}

const std::uint8_t* Reader::Impl::decode(ChunkRef& c, detail::ByteBuffer& buffer) {
  if (c.bad || !locate(c)) return nullptr;
  const std::string where = "chunk at offset " + std::to_string(c.offset);
  if (c.uncompressed_size > kMaxUncompressedChunk) {
    problem(where + ": declares " + std::to_string(c.uncompressed_size) +
            " uncompressed bytes (damaged size field); skipped");
    c.bad = true;
    return nullptr;
  }
  if (!c.compression.empty() && c.uncompressed_size > kAlwaysAllowedChunk &&
      c.uncompressed_size / kMaxExpansion > c.data_size) {
    problem(where + ": " + std::to_string(c.data_size) + " compressed bytes declare " +
            std::to_string(c.uncompressed_size) +
            " uncompressed (more than 1024 times as many: damaged size field); skipped");
    c.bad = true;
    return nullptr;
  }
  const std::uint8_t* src = file.data() + c.data_offset;
  const std::uint8_t* records = nullptr;
  if (c.compression.empty()) {
    if (c.data_size != c.uncompressed_size) {
      problem(where + ": uncompressed chunk of " + std::to_string(c.data_size) +
              " bytes declares " + std::to_string(c.uncompressed_size) + "; skipped");
      c.bad = true;
      return nullptr;
    }
    records = src;  // straight from the mapping: no copy
  } else {
    std::uint8_t* dst = nullptr;
    try {
      dst = buffer.reserve(static_cast<std::size_t>(c.uncompressed_size));
    } catch (const std::bad_alloc&) {
      problem(where + ": cannot allocate " + std::to_string(c.uncompressed_size) +
              " bytes; skipped");
      c.bad = true;
      return nullptr;
    }
    Status s = decompressor.decompress(c.compression, src, static_cast<std::size_t>(c.data_size),
                                       dst, static_cast<std::size_t>(c.uncompressed_size));
    if (!s.ok()) {
      problem(where + ": cannot decompress (" + s.message() + "); skipped");
      c.bad = true;
      return nullptr;
    }
    records = dst;
  }
  if (c.crc != 0) {
    const std::uint32_t crc = base::crc32_update(0, records, c.uncompressed_size);
    if (crc != c.crc) {
      problem(where + ": CRC mismatch (stored " + hex8(c.crc) + ", computed " + hex8(crc) +
              "); skipped");
      c.bad = true;
      return nullptr;
    }
  }
  return records;
}

void Reader::Impl::count_message(std::uint16_t channel_id, std::uint64_t log_time) {
  if (info.message_count == 0) {
    info.start_time_ns = info.end_time_ns = log_time;
  } else {
    info.start_time_ns = std::min(info.start_time_ns, log_time);
    info.end_time_ns = std::max(info.end_time_ns, log_time);
  }
  ++info.message_count;
  ++info.channel_message_counts[channel_id];
}

void Reader::Impl::count_by_decoding() {
  info.message_count = 0;
  info.channel_message_counts.clear();
  if (buffers.empty()) buffers.resize(1);
  for (ChunkRef& c : chunks) {
    const std::uint8_t* records = decode(c, buffers[0]);
    if (records == nullptr) continue;
    walk(c, records, [&](const std::uint8_t* m, std::uint64_t, std::uint64_t) {
      count_message(detail::message_channel_id(m), detail::message_log_time(m));
    });
  }
  for (std::uint64_t off : loose_messages) {
    const std::uint8_t* m = file.data() + off + detail::kRecordPrefix;
    count_message(detail::message_channel_id(m), detail::message_log_time(m));
  }
}

}  // namespace mwd::mcap
