#include "mwd/mcap/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <set>

#include "byte_io.hpp"
#include "compression.hpp"
#include "crc32.hpp"

namespace mwd::mcap {

using core::Result;
using core::Status;
using core::StatusCode;
using detail::Cursor;

namespace {

// A chunk that declares more than this is damaged, not large: refusing it keeps a flipped bit in
// a size field from asking for terabytes.
constexpr std::uint64_t kMaxUncompressedChunk = 4ULL << 30;
// A compressed chunk is believed to expand at most this much before its buffer is allocated
// (zstd and lz4 reach ~1000x only on runs of one byte), or to this size whatever it holds: a
// damaged or hostile size field must not make the reader allocate gigabytes.
constexpr std::uint64_t kMaxExpansion = 1024;
constexpr std::uint64_t kAlwaysAllowedChunk = 64ULL << 20;

std::string hex8(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%08x", v);
  return b;
}
std::string hex2(std::uint8_t v) {
  char b[8];
  std::snprintf(b, sizeof(b), "0x%02x", v);
  return b;
}

// The file, mapped read-only.
class MappedFile {
 public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<std::uint8_t*>(data_), size_);
  }
  Status open(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return {StatusCode::kIoError, "cannot open " + path + ": " + std::strerror(errno)};
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
      const int e = errno;
      ::close(fd);
      return {StatusCode::kIoError, "cannot stat " + path + ": " + std::strerror(e)};
    }
    if (!S_ISREG(st.st_mode)) {
      ::close(fd);
      return {StatusCode::kIoError, path + " is not a regular file"};
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        const int e = errno;
        ::close(fd);
        return {StatusCode::kIoError, "cannot map " + path + ": " + std::strerror(e)};
      }
      ::madvise(p, size_, MADV_SEQUENTIAL);
      data_ = static_cast<const std::uint8_t*>(p);
    }
    ::close(fd);
    return {};
  }
  const std::uint8_t* data() const { return data_; }
  std::size_t size() const { return size_; }

 private:
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
};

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

}  // namespace

struct Reader::Impl {
  std::string path;
  MappedFile file;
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

  void problem(std::string text) {
    if (seen_problems.insert(text).second) info.problems.push_back(std::move(text));
  }

  // Once open returns, info() stays as it is (callers keep references into it): a schema or
  // channel first met inside a chunk during a read is still used, but not added to info.
  bool info_frozen = false;

  void learn_schema(Schema schema) {
    if (schema.id == 0) return;  // invalid by the spec; ignored
    const bool inserted = schemas.emplace(schema.id, schema).second;
    if (inserted && !info_frozen) info.schemas.push_back(std::move(schema));
  }
  void learn_channel(Channel channel) {
    auto [it, inserted] = channels.emplace(channel.id, channel);
    if (!inserted) return;
    channel_by_id[channel.id] = &it->second;
    if (!info_frozen) info.channels.push_back(std::move(channel));
  }

  static bool parse_schema(const std::uint8_t* p, std::uint64_t n, Schema& s) {
    Cursor c(p, n);
    s.id = c.u16();
    s.name = c.string();
    s.encoding = c.string();
    s.data = c.string();
    return c.ok();
  }
  static bool parse_channel(const std::uint8_t* p, std::uint64_t n, Channel& ch) {
    Cursor c(p, n);
    ch.id = c.u16();
    ch.schema_id = c.u16();
    ch.topic = c.string();
    ch.message_encoding = c.string();
    ch.metadata = c.string_map();
    return c.ok();
  }

  // Parses the Chunk record header at c.offset and checks it against what the index said.
  bool locate(ChunkRef& c) {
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
    const std::uint64_t length = detail::load_u64(base + c.offset + 1);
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

  // The chunk's uncompressed records, or null (with a problem listed) when it is damaged.
  const std::uint8_t* decode(ChunkRef& c, detail::ByteBuffer& buffer) {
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
      const std::uint32_t crc = detail::crc32_update(0, records, c.uncompressed_size);
      if (crc != c.crc) {
        problem(where + ": CRC mismatch (stored " + hex8(c.crc) + ", computed " + hex8(crc) +
                "); skipped");
        c.bad = true;
        return nullptr;
      }
    }
    return records;
  }

  // Walks the records of a decoded chunk: learns schemas and channels, hands messages on.
  template <typename OnMessage>
  void walk(const ChunkRef& c, const std::uint8_t* records, OnMessage&& on_message) {
    Cursor cur(records, c.uncompressed_size);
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

  void count_message(std::uint16_t channel_id, std::uint64_t log_time) {
    if (info.message_count == 0) {
      info.start_time_ns = info.end_time_ns = log_time;
    } else {
      info.start_time_ns = std::min(info.start_time_ns, log_time);
      info.end_time_ns = std::max(info.end_time_ns, log_time);
    }
    ++info.message_count;
    ++info.channel_message_counts[channel_id];
  }

  // Counts by decoding every chunk (when there is no Statistics record to trust).
  void count_by_decoding() {
    info.message_count = 0;
    info.channel_message_counts.clear();
    if (buffers.empty()) buffers.resize(1);
    for (ChunkRef& c : chunks) {
      const std::uint8_t* records = decode(c, buffers[0]);
      if (records == nullptr) continue;
      walk(c, records, [&](const std::uint8_t* m, std::uint64_t, std::uint64_t) {
        count_message(detail::load_u16(m), detail::load_u64(m + 6));
      });
    }
    for (std::uint64_t off : loose_messages) {
      const std::uint8_t* m = file.data() + off + detail::kRecordPrefix;
      count_message(detail::load_u16(m), detail::load_u64(m + 6));
    }
  }

  void parse_header() {
    const std::uint8_t* base = file.data();
    const std::uint64_t size = file.size();
    const std::uint64_t pos = detail::kMagicSize;
    if (size - pos < detail::kRecordPrefix || base[pos] != detail::kOpHeader) {
      problem("no Header record at offset 8");
      return;
    }
    const std::uint64_t length = detail::load_u64(base + pos + 1);
    if (length > size - pos - detail::kRecordPrefix) {
      problem("Header record at offset 8 is incomplete");
      return;
    }
    Cursor c(base + pos + detail::kRecordPrefix, length);
    info.profile = c.string();
    info.library = c.string();
    if (!c.ok()) problem("Header record at offset 8 is malformed");
  }

  // Reads the summary through the footer; false (with the reason listed) when it is unusable.
  bool read_summary() {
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
        detail::load_u64(base + footer + 1) != detail::kFooterContent) {
      problem("no Footer record at offset " + std::to_string(footer) + "; read by a linear scan");
      return false;
    }
    const std::uint64_t summary_start = detail::load_u64(base + footer + 9);
    const std::uint64_t summary_offset_start = detail::load_u64(base + footer + 17);
    const std::uint32_t summary_crc = detail::load_u32(base + footer + 25);
    if (summary_start == 0) return false;  // a valid file without summary: nothing to report
    if (summary_start < detail::kMagicSize || summary_start > footer ||
        (summary_offset_start != 0 &&
         (summary_offset_start < summary_start || summary_offset_start > footer))) {
      problem("Footer at offset " + std::to_string(footer) +
              " points outside the file; read by a linear scan");
      return false;
    }
    if (summary_crc != 0) {
      const std::uint32_t crc =
          detail::crc32_update(0, base + summary_start, footer + 1 + 8 + 8 + 8 - summary_start);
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

  // Scans the data section record by record, stopping at DataEnd or the first record that is
  // incomplete or cannot be a record.
  void linear_scan() {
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
      const std::uint64_t length = detail::load_u64(base + pos + 1);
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
            const std::uint64_t t = detail::load_u64(content + 6);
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
            const std::uint32_t crc = detail::crc32_update(0, base, pos);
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

  Status read(const ReadOptions& options,
              const std::function<bool(const MessageView&, const Channel&, const Schema*)>& visit) {
    chunks_read = 0;
    chunks_skipped = 0;
    std::vector<bool> wanted;
    const Channel* last_channel = nullptr;
    const Schema* last_schema = nullptr;
    const bool all_topics = options.topics.empty();
    std::vector<ChunkRef*> blocks;
    ChunkRef loose;
    if (!loose_messages.empty()) {
      loose.loose = true;
      loose.start_time = loose_start;
      loose.end_time = loose_end;
      loose.offset = loose_messages.front();
      blocks.push_back(&loose);
    }
    for (ChunkRef& c : chunks) {
      if (c.end_time < options.start_time_ns || c.start_time >= options.end_time_ns) continue;
      blocks.push_back(&c);
    }
    std::stable_sort(blocks.begin(), blocks.end(), [](const ChunkRef* a, const ChunkRef* b) {
      return a->start_time != b->start_time ? a->start_time < b->start_time : a->offset < b->offset;
    });
    std::size_t i = 0;
    while (i < blocks.size()) {
      // A group: chunks whose time ranges overlap, merged so the order holds across them.
      std::size_t j = i + 1;
      std::uint64_t group_end = blocks[i]->end_time;
      while (j < blocks.size() && blocks[j]->start_time <= group_end) {
        group_end = std::max(group_end, blocks[j]->end_time);
        ++j;
      }
      if (buffers.size() < j - i) buffers.resize(j - i);
      entries.clear();
      for (std::size_t k = i; k < j; ++k) {
        ChunkRef& c = *blocks[k];
        if (c.loose) {
          for (std::uint64_t off : loose_messages) {
            const std::uint8_t* rec = file.data() + off;
            entries.push_back({detail::load_u64(rec + detail::kRecordPrefix + 6), off, 0,
                               rec + detail::kRecordPrefix, detail::load_u64(rec + 1)});
          }
          continue;
        }
        const std::uint8_t* records = decode(c, buffers[k - i]);
        if (records == nullptr) {
          ++chunks_skipped;
          continue;
        }
        ++chunks_read;
        walk(c, records, [&](const std::uint8_t* m, std::uint64_t length, std::uint64_t at) {
          entries.push_back({detail::load_u64(m + 6), c.offset, at, m, length});
        });
      }
      const auto by_time = [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; };
      if (!std::is_sorted(entries.begin(), entries.end(), by_time)) {
        std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
          if (a.log_time != b.log_time) return a.log_time < b.log_time;
          if (a.file_offset != b.file_offset) return a.file_offset < b.file_offset;
          return a.position < b.position;
        });
      }
      if (all_topics == false && wanted.empty()) {
        wanted.assign(65536, false);
        for (const auto& [id, ch] : channels) wanted[id] = options.topics.count(ch.topic) > 0;
      }
      for (const Entry& e : entries) {
        if (e.log_time < options.start_time_ns || e.log_time >= options.end_time_ns) continue;
        MessageView view;
        view.channel_id = detail::load_u16(e.record);
        const Channel* channel = channel_by_id[view.channel_id];
        if (channel == nullptr) {
          problem("message on unknown channel " + std::to_string(view.channel_id) + " skipped");
          continue;
        }
        if (!all_topics) {
          if (wanted.size() <= view.channel_id || !wanted[view.channel_id]) {
            // A channel learnt inside a chunk after the filter was built.
            if (options.topics.count(channel->topic) == 0) continue;
          }
        }
        view.sequence = detail::load_u32(e.record + 2);
        view.log_time_ns = e.log_time;
        view.publish_time_ns = detail::load_u64(e.record + 14);
        view.data = e.record + detail::kMessageFixed;
        view.size = static_cast<std::size_t>(e.length - detail::kMessageFixed);
        if (channel != last_channel) {  // messages come in runs per channel: look up once
          last_channel = channel;
          last_schema = nullptr;
          auto it = schemas.find(channel->schema_id);
          if (channel->schema_id != 0 && it != schemas.end()) last_schema = &it->second;
        }
        const Schema* schema = last_schema;
        if (!visit(view, *channel, schema)) return {};
      }
      i = j;
    }
    return {};
  }
};

Reader::Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Reader::Reader(Reader&& other) noexcept = default;
Reader& Reader::operator=(Reader&& other) noexcept = default;
Reader::~Reader() = default;

Result<Reader> Reader::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  Status s = impl->file.open(path);
  if (!s.ok()) return s;
  const std::uint8_t* base = impl->file.data();
  const std::size_t size = impl->file.size();
  if (size < detail::kMagicSize || std::memcmp(base, detail::kMagic, detail::kMagicSize) != 0) {
    return Status(StatusCode::kInvalidArgument,
                  path + " is not an MCAP file (" +
                      (size < detail::kMagicSize ? std::to_string(size) + " bytes, no magic"
                                                 : std::string("bad magic")) +
                      ")");
  }
  impl->info.file_size = size;
  impl->parse_header();
  impl->info.has_summary = impl->read_summary();
  if (!impl->info.has_summary) impl->linear_scan();
  impl->info_frozen = true;
  return Reader(std::move(impl));
}

const FileInfo& Reader::info() const {
  return impl_->info;
}
const std::vector<std::string>& Reader::problems() const {
  return impl_->info.problems;
}
std::uint64_t Reader::chunks_read() const {
  return impl_->chunks_read;
}
std::uint64_t Reader::chunks_skipped() const {
  return impl_->chunks_skipped;
}
std::uint64_t Reader::incomplete_chunks() const {
  return impl_->incomplete_chunks;
}

core::Status Reader::read_messages(
    const ReadOptions& options,
    const std::function<bool(const MessageView&, const Channel&, const Schema*)>& visit) {
  if (!visit) return {StatusCode::kInvalidArgument, "read_messages needs a visit function"};
  return impl_->read(options, visit);
}

}  // namespace mwd::mcap
