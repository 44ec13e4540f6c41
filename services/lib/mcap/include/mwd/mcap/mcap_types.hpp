#pragma once
// Plain value types of the MCAP file format (https://mcap.dev/spec): schemas, channels and a
// non-owning view of one message. No I/O here.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>

#include "mwd/core/status.hpp"

namespace mwd::mcap {

// How the records of a chunk are compressed. kLz4 is the LZ4 frame format (lz4frame.h).
enum class Compression { kNone, kZstd, kLz4 };

// The name a Chunk record carries: "", "zstd", "lz4".
const char* compression_name(Compression c);

// Parses a user's choice: "none" (also ""), "zstd", "lz4". Fails with kInvalidArgument otherwise.
core::Result<Compression> parse_compression(const std::string& s);

struct Schema {
  std::uint16_t id = 0;  // 0 is reserved by the spec for "no schema"
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;  // 0: no schema
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

// A message as read or to write; data points into a buffer owned by the caller (writer) or by
// the reader (valid only during the visit callback).
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

}  // namespace mwd::mcap
