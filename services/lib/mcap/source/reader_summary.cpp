#include "reader_impl.hpp"

#include <cstring>

#include "mwd/base/crc32.hpp"
#include "record_layout.hpp"

namespace mwd::mcap {

using core::Status;
using core::StatusCode;
using detail::Cursor;
using detail::hex2;
using detail::hex8;

void Reader::Impl::parse_header() {
  const std::uint8_t* base = file.data();
  const std::uint64_t size = file.size();
  const std::uint64_t pos = detail::kMagicSize;
  if (size - pos < detail::kRecordPrefix || base[pos] != detail::kOpHeader) {
    problem("no Header record at offset 8");
    return;
  }
  const std::uint64_t length = detail::record_content_length(base + pos);
  if (length > size - pos - detail::kRecordPrefix) {
    problem("Header record at offset 8 is incomplete");
    return;
  }
  Cursor c(base + pos + detail::kRecordPrefix, length);
  info.profile = c.string();
  info.library = c.string();
  if (!c.ok()) problem("Header record at offset 8 is malformed");
}

bool Reader::Impl::read_summary() {
  const std::uint8_t* base = file.data();
  const std::uint64_t size = file.size();
  const std::uint64_t footer_record = detail::kRecordPrefix + detail::kFooterContent;
  if (size < 2 * detail::kMagicSize + footer_record ||
      std::memcmp(base + size - detail::kMagicSize, detail::kMagic, detail::kMagicSize) != 0) {
    problem("no trailing magic: file truncated or still being written; read by a linear scan");
    return false;
  }
  const std::uint64_t footer = size - detail::kMagicSize - footer_record;
  if (base[footer] != detail::kOpFooter ||
      detail::record_content_length(base + footer) != detail::kFooterContent) {
    problem("no Footer record at offset " + std::to_string(footer) + "; read by a linear scan");
    return false;
  }
  const auto [summary_start, summary_offset_start, summary_crc] =
      detail::load_footer(base + footer + detail::kRecordPrefix);
  if (summary_start == 0) return false;  // a valid file without summary: nothing to report
  if (summary_start < detail::kMagicSize || summary_start > footer ||
      (summary_offset_start != 0 &&
       (summary_offset_start < summary_start || summary_offset_start > footer))) {
    problem("Footer at offset " + std::to_string(footer) +
            " points outside the file; read by a linear scan");
    return false;
  }
  if (summary_crc != 0) {
    const std::uint32_t crc = base::crc32_update(
        0, base + summary_start,
        footer + detail::kRecordPrefix + detail::kFooterSummaryCrcAt - summary_start);
    if (crc != summary_crc) {
      problem("summary CRC mismatch (stored " + hex8(summary_crc) + ", computed " + hex8(crc) +
              "); read by a linear scan");
      return false;
    }
  }
  const std::uint64_t end = summary_offset_start != 0 ? summary_offset_start : footer;
  Cursor cur(base + summary_start, end - summary_start);
  std::vector<Schema> found_schemas;
  std::vector<Channel> found_channels;
  std::vector<ChunkRef> found_chunks;
  bool have_statistics = false;
  FileInfo stats;
  while (cur.remaining() > 0) {
    const std::uint64_t at = summary_start + cur.position();
    const std::uint8_t op = cur.u8();
    const std::uint64_t length = cur.u64();
    const std::uint8_t* content = cur.span(length);
    if (!cur.ok()) {
      problem("summary record at offset " + std::to_string(at) +
              " overruns the summary; read by a linear scan");
      return false;
    }
    bool ok = true;
    if (op == detail::kOpSchema) {
      Schema s;
      ok = parse_schema(content, length, s);
      found_schemas.push_back(std::move(s));
    } else if (op == detail::kOpChannel) {
      Channel ch;
      ok = parse_channel(content, length, ch);
      found_channels.push_back(std::move(ch));
    } else if (op == detail::kOpChunkIndex) {
      Cursor c(content, length);
      ChunkRef ref;
      ref.start_time = c.u64();
      ref.end_time = c.u64();
      ref.offset = c.u64();
      (void)c.u64();  // chunk length: the record says it again
      const std::uint32_t map_bytes = c.u32();
      (void)c.span(map_bytes);
      (void)c.u64();  // message index length
      ref.compression = c.string();
      (void)c.u64();  // compressed size
      ref.uncompressed_size = c.u64();
      ok = c.ok();
      found_chunks.push_back(std::move(ref));
    } else if (op == detail::kOpStatistics) {
      Cursor c(content, length);
      stats.message_count = c.u64();
      (void)c.u16();
      (void)c.u32();
      (void)c.u32();
      (void)c.u32();
      stats.chunk_count = c.u32();
      stats.start_time_ns = c.u64();
      stats.end_time_ns = c.u64();
      const std::uint32_t map_bytes = c.u32();
      const std::uint8_t* map = c.span(map_bytes);
      if (map != nullptr) {
        Cursor m(map, map_bytes);
        while (m.ok() && m.remaining() > 0) {
          const std::uint16_t id = m.u16();
          const std::uint64_t count = m.u64();
          if (m.ok()) stats.channel_message_counts[id] = count;
        }
        if (!m.ok()) ok = false;
      }
      ok = ok && c.ok();
      have_statistics = true;
    }
    if (!ok) {
      problem("summary record " + hex2(op) + " at offset " + std::to_string(at) +
              " is malformed; read by a linear scan");
      return false;
    }
  }
  for (Schema& s : found_schemas) learn_schema(std::move(s));
  for (Channel& ch : found_channels) learn_channel(std::move(ch));
  chunks = std::move(found_chunks);
  for (const ChunkRef& c : chunks) ++info.compression_chunks[c.compression];
  info.chunk_count = chunks.size();
  if (have_statistics) {
    info.message_count = stats.message_count;
    info.start_time_ns = stats.start_time_ns;
    info.end_time_ns = stats.end_time_ns;
    info.channel_message_counts = stats.channel_message_counts;
  } else {
    count_by_decoding();
  }
  return true;
}

}  // namespace mwd::mcap
