#pragma once
// The Reader's state and its parts, one file each: reading the summary (reader_summary.cpp), the
// linear scan of a file without one (reader_scan.cpp), locating and decoding chunks
// (reader_chunks.cpp), and the time-ordered merge of overlapping chunks (reader_merge.cpp).

#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "byte_io.hpp"
#include "compression.hpp"
#include "mwd/mcap/mcap_reader.hpp"
#include "readable_bytes.hpp"

namespace mwd::mcap {
namespace detail {

inline std::string hex8(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%08x", v);
  return b;
}
inline std::string hex2(std::uint8_t v) {
  char b[8];
  std::snprintf(b, sizeof(b), "0x%02x", v);
  return b;
}

struct ChunkRef {
  std::uint64_t offset = 0;  // of the Chunk record
  std::uint64_t start_time = 0, end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::string compression;
  bool located = false;  // the record's header has been parsed and checked
  std::uint32_t crc = 0;
  std::uint64_t data_offset = 0, data_size = 0;  // the records field in the file
  bool bad = false;                              // found damaged: skip
  bool loose = false;                            // not a chunk: the messages written outside chunks
};

struct Entry {
  std::uint64_t log_time;
  std::uint64_t file_offset;  // of the chunk (or loose message): file order, for ties
  std::uint64_t position;     // within the chunk
  const std::uint8_t* record;
  std::uint64_t length;
};

}  // namespace detail

struct Reader::Impl {
  using ChunkRef = detail::ChunkRef;
  using Entry = detail::Entry;

  std::string path;
  detail::ReadableBytes file;
  FileInfo info;
  std::set<std::string> seen_problems;
  std::map<std::uint16_t, Channel> channels;
  std::map<std::uint16_t, Schema> schemas;
  std::vector<const Channel*> channel_by_id = std::vector<const Channel*>(65536, nullptr);
  std::vector<ChunkRef> chunks;
  std::vector<std::uint64_t> loose_messages;  // offsets of Message records outside chunks
  std::uint64_t loose_start = 0, loose_end = 0;
  std::uint64_t incomplete_chunks = 0;
  std::uint64_t chunks_read = 0, chunks_skipped = 0;

  detail::Decompressor decompressor;
  std::vector<detail::ByteBuffer> buffers;
  std::vector<Entry> entries;

  // Once open returns, info() stays as it is (callers keep references into it): a schema or
  // channel first met inside a chunk during a read is still used, but not added to info.
  bool info_frozen = false;

  void problem(std::string text) {
    if (seen_problems.insert(text).second) info.problems.push_back(std::move(text));
  }
  void learn_schema(Schema schema);
  void learn_channel(Channel channel);
  static bool parse_schema(const std::uint8_t* p, std::uint64_t n, Schema& s);
  static bool parse_channel(const std::uint8_t* p, std::uint64_t n, Channel& ch);

  // Checks the magic and reads the header, then the summary or, without one, the whole file.
  core::Status load(std::uint64_t size);

  // Parses the Chunk record header at c.offset and checks it against what the index said.
  bool locate(ChunkRef& c);
  // The chunk's uncompressed records, or null (with a problem listed) when it is damaged.
  const std::uint8_t* decode(ChunkRef& c, detail::ByteBuffer& buffer);

  // Walks the records of a decoded chunk: learns schemas and channels, hands messages on.
  template <typename OnMessage>
  void walk(const ChunkRef& c, const std::uint8_t* records, OnMessage&& on_message) {
    detail::Cursor cur(records, c.uncompressed_size);
    while (cur.remaining() > 0) {
      const std::uint64_t at = cur.position();
      const std::uint8_t op = cur.u8();
      const std::uint64_t length = cur.u64();
      const std::uint8_t* content = cur.span(length);
      if (!cur.ok()) {
        problem("chunk at offset " + std::to_string(c.offset) + ": record at +" +
                std::to_string(at) + " overruns the chunk; rest of the chunk skipped");
        return;
      }
      if (op == detail::kOpMessage) {
        if (length < detail::kMessageFixed) {
          problem("chunk at offset " + std::to_string(c.offset) + ": message at +" +
                  std::to_string(at) + " too short; skipped");
          continue;
        }
        on_message(content, length, at);
      } else if (op == detail::kOpSchema) {
        Schema s;
        if (parse_schema(content, length, s)) learn_schema(std::move(s));
      } else if (op == detail::kOpChannel) {
        Channel ch;
        if (parse_channel(content, length, ch)) learn_channel(std::move(ch));
      }
    }
  }

  void count_message(std::uint16_t channel_id, std::uint64_t log_time);
  // Counts by decoding every chunk (when there is no Statistics record to trust).
  void count_by_decoding();

  void parse_header();
  // Reads the summary through the footer; false (with the reason listed) when it is unusable.
  bool read_summary();
  // Scans the data section record by record, stopping at DataEnd or the first record that is
  // incomplete or cannot be a record.
  void linear_scan();

  // Visits the messages in log-time order, merging chunks whose time ranges overlap.
  core::Status read(
      const ReadOptions& options,
      const std::function<bool(const MessageView&, const Channel&, const Schema*)>& visit);
};

}  // namespace mwd::mcap
