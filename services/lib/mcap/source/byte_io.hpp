#pragma once
// Little-endian encoding of MCAP's primitive types, and a bounds-checked cursor for decoding
// them. A cursor that runs past its end turns !ok() and yields zeros; it never reads outside.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace mwd::mcap::detail {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
constexpr std::size_t kMagicSize = sizeof(kMagic);
constexpr std::size_t kRecordPrefix = 1 + 8;          // opcode, content length
constexpr std::size_t kFooterContent = 8 + 8 + 4;     // summary_start, offset start, crc
constexpr std::size_t kMessageFixed = 2 + 4 + 8 + 8;  // channel, sequence, log/publish time

enum Opcode : std::uint8_t {
  kOpHeader = 0x01,
  kOpFooter = 0x02,
  kOpSchema = 0x03,
  kOpChannel = 0x04,
  kOpMessage = 0x05,
  kOpChunk = 0x06,
  kOpMessageIndex = 0x07,
  kOpChunkIndex = 0x08,
  kOpAttachment = 0x09,
  kOpAttachmentIndex = 0x0A,
  kOpStatistics = 0x0B,
  kOpMetadata = 0x0C,
  kOpMetadataIndex = 0x0D,
  kOpSummaryOffset = 0x0E,
  kOpDataEnd = 0x0F,
};

inline std::uint16_t load_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t load_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
inline std::uint64_t load_u64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(load_u32(p)) | static_cast<std::uint64_t>(load_u32(p + 4))
                                                       << 32;
}

inline void store_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void store_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void store_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Appends encoded values to a byte vector.
class Encoder {
 public:
  explicit Encoder(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) {
    grow(2, [v](std::uint8_t* p) { store_u16(p, v); });
  }
  void u32(std::uint32_t v) {
    grow(4, [v](std::uint8_t* p) { store_u32(p, v); });
  }
  void u64(std::uint64_t v) {
    grow(8, [v](std::uint8_t* p) { store_u64(p, v); });
  }
  void bytes(const void* data, std::size_t size) {
    const auto* b = static_cast<const std::uint8_t*>(data);
    out_.insert(out_.end(), b, b + size);
  }
  void string(const std::string& s) {  // uint32 length prefix
    u32(static_cast<std::uint32_t>(s.size()));
    bytes(s.data(), s.size());
  }
  void string_map(const std::map<std::string, std::string>& m) {
    const std::size_t at = begin_length32();
    for (const auto& [key, value] : m) {
      string(key);
      string(value);
    }
    end_length32(at);
  }
  // A uint32 byte length patched in once the content is written.
  std::size_t begin_length32() {
    u32(0);
    return out_.size();
  }
  void end_length32(std::size_t at) {
    store_u32(out_.data() + at - 4, static_cast<std::uint32_t>(out_.size() - at));
  }
  // A record: opcode and a uint64 content length patched in by end_record.
  std::size_t begin_record(std::uint8_t opcode) {
    u8(opcode);
    u64(0);
    return out_.size();
  }
  void end_record(std::size_t at) {
    store_u64(out_.data() + at - 8, static_cast<std::uint64_t>(out_.size() - at));
  }

 private:
  template <typename F>
  void grow(std::size_t n, F store) {
    const std::size_t at = out_.size();
    out_.resize(at + n);
    store(out_.data() + at);
  }
  std::vector<std::uint8_t>& out_;
};

// Reads encoded values from a byte range.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}
  bool ok() const { return ok_; }
  std::size_t remaining() const { return n_ - pos_; }
  std::size_t position() const { return pos_; }
  const std::uint8_t* here() const { return p_ + pos_; }

  std::uint8_t u8() { return take(1) ? p_[pos_ - 1] : 0; }
  std::uint16_t u16() { return take(2) ? load_u16(p_ + pos_ - 2) : 0; }
  std::uint32_t u32() { return take(4) ? load_u32(p_ + pos_ - 4) : 0; }
  std::uint64_t u64() { return take(8) ? load_u64(p_ + pos_ - 8) : 0; }
  std::string string() {
    const std::uint32_t n = u32();
    if (!ok_ || !take(n)) return {};
    return std::string(reinterpret_cast<const char*>(p_ + pos_ - n), n);
  }
  // A sub-range of n bytes; null (and !ok()) when fewer remain.
  const std::uint8_t* span(std::uint64_t n) {
    if (!take(n)) return nullptr;
    return p_ + pos_ - n;
  }
  std::map<std::string, std::string> string_map() {
    std::map<std::string, std::string> m;
    const std::uint32_t n = u32();
    const std::uint8_t* b = span(n);
    if (b == nullptr) return m;
    Cursor inner(b, n);
    while (inner.ok() && inner.remaining() > 0) {
      std::string key = inner.string();
      std::string value = inner.string();
      if (inner.ok()) m[std::move(key)] = std::move(value);
    }
    if (!inner.ok()) ok_ = false;
    return m;
  }

 private:
  bool take(std::uint64_t n) {
    if (!ok_ || n > n_ - pos_) {
      ok_ = false;
      return false;
    }
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace mwd::mcap::detail
