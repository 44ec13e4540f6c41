#include "reader_impl.hpp"

#include <algorithm>

#include "mwd/base/crc32.hpp"
#include "record_layout.hpp"

namespace mwd::mcap {

using core::Status;
using core::StatusCode;
using detail::Cursor;
using detail::hex2;
using detail::hex8;

void Reader::Impl::linear_scan() {
  const std::uint8_t* base = file.data();
  const std::uint64_t size = file.size();
  std::uint64_t pos = detail::kMagicSize;
  bool ended = false;
  while (pos < size) {
    if (size - pos < detail::kRecordPrefix) {
      problem("file ends inside a record header at offset " + std::to_string(pos) + " (" +
              std::to_string(size - pos) + " bytes left): truncated");
      break;
    }
    const std::uint8_t op = base[pos];
    const std::uint64_t length = detail::record_content_length(base + pos);
    if (op == 0) {
      problem("invalid opcode 0x00 at offset " + std::to_string(pos) + ": garbage; scan stopped");
      break;
    }
    if (length > size - pos - detail::kRecordPrefix) {
      problem("record " + hex2(op) + " at offset " + std::to_string(pos) + " declares " +
              std::to_string(length) + " bytes but only " +
              std::to_string(size - pos - detail::kRecordPrefix) +
              " remain: truncated or damaged; scan stopped");
      if (op == detail::kOpChunk) ++incomplete_chunks;
      break;
    }
    const std::uint8_t* content = base + pos + detail::kRecordPrefix;
    switch (op) {
      case detail::kOpSchema: {
        Schema s;
        if (parse_schema(content, length, s)) {
          learn_schema(std::move(s));
        } else {
          problem("malformed Schema record at offset " + std::to_string(pos));
        }
        break;
      }
      case detail::kOpChannel: {
        Channel ch;
        if (parse_channel(content, length, ch)) {
          learn_channel(std::move(ch));
        } else {
          problem("malformed Channel record at offset " + std::to_string(pos));
        }
        break;
      }
      case detail::kOpMessage:
        if (length < detail::kMessageFixed) {
          problem("malformed Message record at offset " + std::to_string(pos));
        } else {
          const std::uint64_t t = detail::message_log_time(content);
          if (loose_messages.empty()) loose_start = loose_end = t;
          loose_start = std::min(loose_start, t);
          loose_end = std::max(loose_end, t);
          loose_messages.push_back(pos);
        }
        break;
      case detail::kOpChunk: {
        ChunkRef ref;
        ref.offset = pos;
        if (locate(ref)) {
          chunks.push_back(ref);
          ++info.compression_chunks[ref.compression];
        }
        break;
      }
      case detail::kOpDataEnd: {
        Cursor c(content, length);
        const std::uint32_t stored = c.u32();
        if (c.ok() && stored != 0) {
          const std::uint32_t crc = base::crc32_update(0, base, pos);
          if (crc != stored) {
            problem("data section CRC mismatch (stored " + hex8(stored) + ", computed " +
                    hex8(crc) + ")");
          }
        }
        ended = true;
        break;
      }
      case detail::kOpFooter:
        ended = true;
        break;
      case detail::kOpHeader:
        if (pos != detail::kMagicSize)
          problem("second Header record at offset " + std::to_string(pos));
        break;
      default:
        if (op > detail::kOpDataEnd && op < 0x80) {
          problem("unknown record opcode " + hex2(op) + " at offset " + std::to_string(pos) +
                  " skipped");
        }
        break;
    }
    pos += detail::kRecordPrefix + length;
    if (ended) break;
  }
  info.chunk_count = chunks.size();
  count_by_decoding();
}

}  // namespace mwd::mcap
