#include "mwd/mcap/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "byte_io.hpp"
#include "compression.hpp"
#include "mwd/base/crc32.hpp"

namespace mwd::mcap {

using core::Result;
using core::Status;
using core::StatusCode;
using detail::Encoder;

namespace {

struct ChunkIndexEntry {
  std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0, compressed_size = 0, uncompressed_size = 0;
};

}  // namespace

struct Writer::Impl {
  std::string path;
  WriterOptions options;
  std::FILE* file = nullptr;
  int fd = -1;  // a real file's descriptor (unbuffered stream): -1 for memory
  bool open = false;
  Status failure;  // sticky: the first I/O error

  // The file as it stood after the last record that reached it whole (a chunk with its indexes,
  // a schema, a channel): where close() ends the data section after a failed write.
  std::uint64_t good_offset = 0;
  std::uint32_t good_crc = 0;
  // Disk space held beyond the end (fallocate, KEEP_SIZE) for the next chunk and the summary, so
  // that a full disk refuses a chunk before it is begun and the summary still fits after it.
  std::uint64_t reserved_end = 0;
  bool can_reserve = true;                            // false on a file system without fallocate
  std::uint64_t schema_bytes = 0, channel_bytes = 0;  // their records, repeated in the summary

  std::uint64_t offset = 0;  // bytes handed to the file
  std::uint32_t crc = 0;     // running CRC of the current section
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  // What the file holds (chunks written): the statistics. The open chunk's are counted apart.
  std::vector<std::uint64_t> channel_counts;  // by channel id
  std::uint64_t messages = 0;
  std::uint64_t start_time = 0, end_time = 0;
  std::uint64_t chunk_messages = 0;
  std::map<std::uint16_t, std::uint64_t> chunk_channel_counts;

  // The open chunk: its uncompressed records and, per channel, (log time, offset) pairs.
  std::vector<std::uint8_t> chunk;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index;
  std::uint64_t chunk_start = 0, chunk_end = 0;
  bool chunk_has_messages = false;
  std::vector<ChunkIndexEntry> chunk_indexes;
  detail::Compressor compressor;
  std::vector<std::uint8_t> scratch;

  // open_memory: the stream's buffer (open_memstream), copied to memory_out when closed.
  char* memory = nullptr;
  std::size_t memory_size = 0;
  std::vector<std::uint8_t>* memory_out = nullptr;

  Impl(std::string p, const WriterOptions& o)
      : path(std::move(p)), options(o), compressor(o.compression, o.zstd_level) {}
  ~Impl() { std::free(memory); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  Status emit(const void* data, std::size_t size) {
    if (!failure.ok()) return failure;
    if (size == 0) return {};
    if (std::fwrite(data, 1, size, file) != size) {
      failure = Status(StatusCode::kIoError, "cannot write " + path + ": " + std::strerror(errno));
      return failure;
    }
    if (options.crc) crc = base::crc32_update(crc, data, size);
    offset += size;
    return {};
  }
  Status emit(const std::vector<std::uint8_t>& bytes) { return emit(bytes.data(), bytes.size()); }

  Status write_record(std::uint8_t opcode, const std::vector<std::uint8_t>& content) {
    std::uint8_t prefix[detail::kRecordPrefix];
    prefix[0] = opcode;
    detail::store_u64(prefix + 1, content.size());
    Status s = emit(prefix, sizeof(prefix));
    if (!s.ok()) return s;
    return emit(content);
  }

  static void encode_schema(std::vector<std::uint8_t>& out, const Schema& schema) {
    Encoder e(out);
    const std::size_t at = e.begin_record(detail::kOpSchema);
    e.u16(schema.id);
    e.string(schema.name);
    e.string(schema.encoding);
    e.string(schema.data);  // uint32 length-prefixed bytes: same layout as a string
    e.end_record(at);
  }
  static void encode_channel(std::vector<std::uint8_t>& out, const Channel& channel) {
    Encoder e(out);
    const std::size_t at = e.begin_record(detail::kOpChannel);
    e.u16(channel.id);
    e.u16(channel.schema_id);
    e.string(channel.topic);
    e.string(channel.message_encoding);
    e.string_map(channel.metadata);
    e.end_record(at);
  }

  void mark_good() {
    good_offset = offset;
    good_crc = crc;
  }

  // An upper bound of DataEnd, the summary (with one more chunk index), summary offsets, footer.
  std::uint64_t tail_bound() const {
    const std::uint64_t per_chunk_index = 9 + 8 * 4 + 4 + 10 * channels.size() + 8 + 4 +
                                          std::strlen(compression_name(options.compression)) + 8 +
                                          8;
    return 13 + schema_bytes + channel_bytes + (9 + 46 + 10 * channels.size()) +
           (chunk_indexes.size() + 1) * per_chunk_index + 4 * 26 + 37 + 64;
  }

  // Holds the space for `bytes` more and the tail after them; a refusal (ENOSPC) is the sticky
  // failure, before anything of those bytes is written.
  Status reserve(std::uint64_t bytes) {
    if (!failure.ok()) return failure;
    if (fd < 0 || !can_reserve) return {};
    const std::uint64_t need = offset + bytes + tail_bound();
    if (need <= reserved_end) return {};
    // A chunk's worth ahead: one fallocate per chunk at most.
    const std::uint64_t want = need + options.chunk_size;
    if (::fallocate(fd, FALLOC_FL_KEEP_SIZE, static_cast<off_t>(offset),
                    static_cast<off_t>(want - offset)) == 0) {
      reserved_end = want;
      return {};
    }
    if (errno == EOPNOTSUPP || errno == ENOSYS) {
      can_reserve = false;  // written unguarded; a failure is then cut back in close()
      return {};
    }
    if (::fallocate(fd, FALLOC_FL_KEEP_SIZE, static_cast<off_t>(offset),
                    static_cast<off_t>(need - offset)) == 0) {
      reserved_end = need;
      return {};
    }
    failure = Status(StatusCode::kIoError, "cannot write " + path + ": " + std::strerror(errno));
    return failure;
  }

  Status end_chunk() {
    if (chunk.empty()) return failure;
    if (!failure.ok()) return failure;
    const std::uint64_t chunk_offset = offset;
    const std::uint32_t records_crc =
        options.crc ? base::crc32_update(0, chunk.data(), chunk.size()) : 0;
    const std::uint8_t* compressed = nullptr;
    std::size_t compressed_size = 0;
    Status s = compressor.compress(chunk.data(), chunk.size(), &compressed, &compressed_size);
    if (!s.ok()) {
      failure = s;
      return s;
    }
    const std::string compression = compression_name(options.compression);
    scratch.clear();
    Encoder e(scratch);
    e.u8(detail::kOpChunk);
    e.u64(8 + 8 + 8 + 4 + 4 + compression.size() + 8 + compressed_size);
    e.u64(chunk_has_messages ? chunk_start : 0);
    e.u64(chunk_has_messages ? chunk_end : 0);
    e.u64(chunk.size());
    e.u32(records_crc);
    e.string(compression);
    e.u64(compressed_size);
    std::uint64_t index_bytes = 0;
    for (const auto& [channel_id, pairs] : chunk_index)
      index_bytes += 9 + 2 + 4 + 16 * pairs.size();
    s = reserve(scratch.size() + compressed_size + index_bytes);
    if (s.ok()) s = emit(scratch);
    if (s.ok()) s = emit(compressed, compressed_size);
    if (!s.ok()) return s;

    ChunkIndexEntry entry;
    entry.start_time = chunk_has_messages ? chunk_start : 0;
    entry.end_time = chunk_has_messages ? chunk_end : 0;
    entry.offset = chunk_offset;
    entry.length = offset - chunk_offset;
    entry.compressed_size = compressed_size;
    entry.uncompressed_size = chunk.size();
    const std::uint64_t index_start = offset;
    for (const auto& [channel_id, pairs] : chunk_index) {
      entry.message_index_offsets[channel_id] = offset;
      scratch.clear();
      Encoder m(scratch);
      const std::size_t at = m.begin_record(detail::kOpMessageIndex);
      m.u16(channel_id);
      m.u32(static_cast<std::uint32_t>(pairs.size() * 16));
      for (const auto& [log_time, record_offset] : pairs) {
        m.u64(log_time);
        m.u64(record_offset);
      }
      m.end_record(at);
      s = emit(scratch);
      if (!s.ok()) return s;
    }
    entry.message_index_length = offset - index_start;
    chunk_indexes.push_back(std::move(entry));
    // Hand every ended chunk to the OS at once: a process killed later leaves it readable.
    if (std::fflush(file) != 0) {
      failure = Status(StatusCode::kIoError, "cannot write " + path + ": " + std::strerror(errno));
      return failure;
    }

    if (chunk_has_messages) {
      start_time = messages == 0 ? chunk_start : std::min(start_time, chunk_start);
      end_time = messages == 0 ? chunk_end : std::max(end_time, chunk_end);
    }
    messages += chunk_messages;
    for (const auto& [channel_id, n] : chunk_channel_counts) channel_counts[channel_id] += n;
    mark_good();
    drop_chunk();
    return {};
  }

  void drop_chunk() {
    chunk.clear();
    chunk_index.clear();
    chunk_has_messages = false;
    chunk_messages = 0;
    chunk_channel_counts.clear();
  }

  // After a failure: the data section ends at the last whole record, the open chunk is dropped,
  // and the summary is written there (into the reserved space). If even that fails, the file is
  // cut back to the last whole record: unindexed, but every chunk in it reads.
  Status salvage() {
    const std::uint64_t lost = chunk_messages;
    Status first = failure;
    drop_chunk();
    if (fd < 0) return first;
    if (offset != good_offset) {
      if (::ftruncate(fd, static_cast<off_t>(good_offset)) != 0 ||
          std::fseek(file, static_cast<long>(good_offset), SEEK_SET) != 0) {
        return first;
      }
      offset = good_offset;
      crc = good_crc;
    }
    std::clearerr(file);
    failure = {};
    const Status tail = finish();
    if (!tail.ok()) (void)::ftruncate(fd, static_cast<off_t>(good_offset));
    const std::string held = "holding " + std::to_string(messages) + " messages";
    std::string note =
        tail.ok() ? "; the file is closed with its summary, " + held
                  : "; the file ends at its last whole chunk, " + held + ", without a summary";
    if (lost > 0) note += " (" + std::to_string(lost) + " of the last chunk not written)";
    return Status(first.code(), first.message() + note);
  }

  Status finish() {
    Status s = end_chunk();
    if (!s.ok()) return s;
    // DataEnd carries the CRC of everything before it.
    const std::uint32_t data_crc = options.crc ? crc : 0;
    scratch.clear();
    Encoder d(scratch);
    d.u32(data_crc);
    s = write_record(detail::kOpDataEnd, scratch);
    if (!s.ok()) return s;

    crc = 0;  // the summary CRC starts at the summary
    const std::uint64_t summary_start = offset;
    struct Group {
      std::uint8_t opcode;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto write_group = [&](std::uint8_t opcode, const std::vector<std::uint8_t>& bytes) -> Status {
      if (bytes.empty()) return {};
      groups.push_back({opcode, offset, bytes.size()});
      return emit(bytes);
    };
    std::vector<std::uint8_t> group;
    for (const Schema& schema : schemas) encode_schema(group, schema);
    s = write_group(detail::kOpSchema, group);
    group.clear();
    for (const Channel& channel : channels) encode_channel(group, channel);
    if (s.ok()) s = write_group(detail::kOpChannel, group);

    group.clear();
    {
      Encoder e(group);
      const std::size_t at = e.begin_record(detail::kOpStatistics);
      e.u64(messages);
      e.u16(static_cast<std::uint16_t>(schemas.size()));
      e.u32(static_cast<std::uint32_t>(channels.size()));
      e.u32(0);  // attachments
      e.u32(0);  // metadata
      e.u32(static_cast<std::uint32_t>(chunk_indexes.size()));
      e.u64(messages > 0 ? start_time : 0);
      e.u64(messages > 0 ? end_time : 0);
      const std::size_t map_at = e.begin_length32();
      for (std::size_t id = 0; id < channel_counts.size(); ++id) {
        if (channel_counts[id] == 0) continue;
        e.u16(static_cast<std::uint16_t>(id));
        e.u64(channel_counts[id]);
      }
      e.end_length32(map_at);
      e.end_record(at);
    }
    if (s.ok()) s = write_group(detail::kOpStatistics, group);

    group.clear();
    for (const ChunkIndexEntry& c : chunk_indexes) {
      Encoder e(group);
      const std::size_t at = e.begin_record(detail::kOpChunkIndex);
      e.u64(c.start_time);
      e.u64(c.end_time);
      e.u64(c.offset);
      e.u64(c.length);
      const std::size_t map_at = e.begin_length32();
      for (const auto& [channel_id, index_offset] : c.message_index_offsets) {
        e.u16(channel_id);
        e.u64(index_offset);
      }
      e.end_length32(map_at);
      e.u64(c.message_index_length);
      e.string(compression_name(options.compression));
      e.u64(c.compressed_size);
      e.u64(c.uncompressed_size);
      e.end_record(at);
    }
    if (s.ok()) s = write_group(detail::kOpChunkIndex, group);
    if (!s.ok()) return s;

    const std::uint64_t summary_offset_start = offset;
    group.clear();
    for (const Group& g : groups) {
      Encoder e(group);
      const std::size_t at = e.begin_record(detail::kOpSummaryOffset);
      e.u8(g.opcode);
      e.u64(g.start);
      e.u64(g.length);
      e.end_record(at);
    }
    s = emit(group);
    if (!s.ok()) return s;

    // The footer's CRC covers the summary, the summary offsets and the footer up to its CRC.
    scratch.clear();
    Encoder f(scratch);
    f.u8(detail::kOpFooter);
    f.u64(detail::kFooterContent);
    f.u64(summary_start);
    f.u64(summary_offset_start);
    s = emit(scratch);
    if (!s.ok()) return s;
    scratch.clear();
    Encoder f2(scratch);
    f2.u32(options.crc ? crc : 0);
    f2.bytes(detail::kMagic, detail::kMagicSize);
    s = emit(scratch);
    if (!s.ok()) return s;
    if (std::fflush(file) != 0) {
      failure = Status(StatusCode::kIoError, "cannot write " + path + ": " + std::strerror(errno));
    }
    // The space held beyond the end goes back (truncating to the size releases it).
    if (failure.ok() && fd >= 0 && reserved_end > offset) {
      (void)::ftruncate(fd, static_cast<off_t>(offset));
    }
    return failure;
  }
};

Writer::Writer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Writer::Writer(Writer&& other) noexcept = default;
Writer& Writer::operator=(Writer&& other) noexcept {
  if (this != &other) {
    if (impl_ && impl_->open) (void)close();
    impl_ = std::move(other.impl_);
  }
  return *this;
}
Writer::~Writer() {
  if (impl_ && impl_->open) (void)close();
}

Result<Writer> Writer::open(const std::string& path, const WriterOptions& options) {
  if (options.chunk_size == 0) {
    return Status(StatusCode::kInvalidArgument, "chunk_size must be at least 1 byte");
  }
  auto impl = std::make_unique<Impl>(path, options);
  impl->file = std::fopen(path.c_str(), "wb");
  if (impl->file == nullptr) {
    return Status(StatusCode::kIoError, "cannot create " + path + ": " + std::strerror(errno));
  }
  // Unbuffered: records are emitted whole (a chunk at a time), and after a failed write the
  // file's length is exactly what was written, so close() can end it at the last whole record.
  std::setvbuf(impl->file, nullptr, _IONBF, 0);
  impl->fd = ::fileno(impl->file);
  return start(std::move(impl));
}

Result<Writer> Writer::open_memory(std::vector<std::uint8_t>& out, const WriterOptions& options) {
  if (options.chunk_size == 0) {
    return Status(StatusCode::kInvalidArgument, "chunk_size must be at least 1 byte");
  }
  auto impl = std::make_unique<Impl>("the buffer", options);
  impl->file = ::open_memstream(&impl->memory, &impl->memory_size);
  if (impl->file == nullptr) {
    return Status(StatusCode::kIoError,
                  std::string("cannot open a memory stream: ") + std::strerror(errno));
  }
  impl->memory_out = &out;
  return start(std::move(impl));
}

Result<Writer> Writer::start(std::unique_ptr<Impl> impl) {
  const WriterOptions& options = impl->options;
  impl->open = true;
  impl->chunk.reserve(
      static_cast<std::size_t>(std::min<std::uint64_t>(options.chunk_size, 64U << 20)) + 4096);
  std::vector<std::uint8_t> bytes(detail::kMagic, detail::kMagic + detail::kMagicSize);
  Encoder e(bytes);
  const std::size_t at = e.begin_record(detail::kOpHeader);
  e.string(options.profile);
  e.string(options.library);
  e.end_record(at);
  Status s = impl->reserve(bytes.size());
  if (s.ok()) s = impl->emit(bytes);
  if (!s.ok()) {
    std::fclose(impl->file);
    // Nothing of a file is in it: leave no empty file behind (a recorder restarted on a full
    // disk would leave one per attempt).
    if (impl->fd >= 0) std::remove(impl->path.c_str());
    return s;
  }
  impl->mark_good();
  return Writer(std::move(impl));
}

Result<std::uint16_t> Writer::add_schema(const std::string& name, const std::string& encoding,
                                         const std::string& data) {
  if (!impl_ || !impl_->open) return Status(StatusCode::kInvalidArgument, "writer is closed");
  if (!impl_->failure.ok()) return impl_->failure;
  if (impl_->schemas.size() >= 0xFFFF) {
    return Status(StatusCode::kInvalidArgument, "more than 65535 schemas");
  }
  Schema schema{static_cast<std::uint16_t>(impl_->schemas.size() + 1), name, encoding, data};
  // Straight into the data section (not a chunk), so a cut later in the file keeps it.
  impl_->scratch.clear();
  Impl::encode_schema(impl_->scratch, schema);
  // Twice: here and in the summary.
  Status s = impl_->reserve(2 * impl_->scratch.size());
  if (s.ok()) s = impl_->emit(impl_->scratch);
  if (!s.ok()) return s;
  impl_->schema_bytes += impl_->scratch.size();
  impl_->mark_good();
  impl_->schemas.push_back(std::move(schema));
  return impl_->schemas.back().id;
}

Result<std::uint16_t> Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                          const std::string& message_encoding,
                                          const std::map<std::string, std::string>& metadata) {
  if (!impl_ || !impl_->open) return Status(StatusCode::kInvalidArgument, "writer is closed");
  if (!impl_->failure.ok()) return impl_->failure;
  if (schema_id > impl_->schemas.size()) {
    return Status(StatusCode::kInvalidArgument,
                  "channel '" + topic + "': unknown schema id " + std::to_string(schema_id));
  }
  if (impl_->channels.size() >= 0xFFFF) {
    return Status(StatusCode::kInvalidArgument, "more than 65535 channels");
  }
  // Ids start at 1 like schemas: some readers treat channel 0 as unset.
  Channel channel{static_cast<std::uint16_t>(impl_->channels.size() + 1), schema_id, topic,
                  message_encoding, metadata};
  impl_->scratch.clear();
  Impl::encode_channel(impl_->scratch, channel);
  Status s = impl_->reserve(2 * impl_->scratch.size());
  if (s.ok()) s = impl_->emit(impl_->scratch);
  if (!s.ok()) return s;
  impl_->channel_bytes += impl_->scratch.size();
  impl_->mark_good();
  impl_->channels.push_back(std::move(channel));
  impl_->channel_counts.resize(impl_->channels.size() + 1, 0);
  return impl_->channels.back().id;
}

Status Writer::write(const MessageView& message) {
  if (!impl_ || !impl_->open) return {StatusCode::kInvalidArgument, "writer is closed"};
  Impl& w = *impl_;
  if (!w.failure.ok()) return w.failure;
  if (message.channel_id == 0 || message.channel_id > w.channels.size()) {
    return {StatusCode::kInvalidArgument,
            "message on unknown channel " + std::to_string(message.channel_id)};
  }
  if (message.data == nullptr && message.size > 0) {
    return {StatusCode::kInvalidArgument, "message with null data and size > 0"};
  }
  const std::uint64_t record_offset = w.chunk.size();
  const std::size_t at = w.chunk.size();
  w.chunk.resize(at + detail::kRecordPrefix + detail::kMessageFixed + message.size);
  std::uint8_t* p = w.chunk.data() + at;
  p[0] = detail::kOpMessage;
  detail::store_u64(p + 1, detail::kMessageFixed + message.size);
  detail::store_u16(p + 9, message.channel_id);
  detail::store_u32(p + 11, message.sequence);
  detail::store_u64(p + 15, message.log_time_ns);
  detail::store_u64(p + 23, message.publish_time_ns);
  if (message.size > 0) std::memcpy(p + 31, message.data, message.size);
  w.chunk_index[message.channel_id].emplace_back(message.log_time_ns, record_offset);

  if (!w.chunk_has_messages) {
    w.chunk_start = w.chunk_end = message.log_time_ns;
    w.chunk_has_messages = true;
  } else {
    w.chunk_start = std::min(w.chunk_start, message.log_time_ns);
    w.chunk_end = std::max(w.chunk_end, message.log_time_ns);
  }
  ++w.chunk_messages;
  ++w.chunk_channel_counts[message.channel_id];
  if (w.chunk.size() >= w.options.chunk_size) return w.end_chunk();
  return {};
}

Status Writer::flush() {
  if (!impl_ || !impl_->open) return {StatusCode::kInvalidArgument, "writer is closed"};
  Status s = impl_->end_chunk();
  if (!s.ok()) return s;
  // Schema and channel records added since the last chunk reach the OS too.
  if (std::fflush(impl_->file) != 0) {
    impl_->failure =
        Status(StatusCode::kIoError, "cannot write " + impl_->path + ": " + std::strerror(errno));
  }
  return impl_->failure;
}

Status Writer::close() {
  if (!impl_ || !impl_->open) return {};
  Status s = impl_->failure.ok() ? impl_->finish() : impl_->failure;
  if (!s.ok()) s = impl_->salvage();
  impl_->open = false;
  if (std::fclose(impl_->file) != 0 && s.ok()) {
    s = Status(StatusCode::kIoError, "cannot close " + impl_->path + ": " + std::strerror(errno));
  }
  impl_->file = nullptr;
  if (impl_->memory_out != nullptr) {
    const auto* bytes = reinterpret_cast<const std::uint8_t*>(impl_->memory);
    impl_->memory_out->assign(bytes, bytes + impl_->memory_size);
  }
  return s;
}

std::uint64_t Writer::bytes_written() const {
  return impl_ ? impl_->offset : 0;
}
std::uint64_t Writer::message_count() const {
  return impl_ ? impl_->messages + impl_->chunk_messages : 0;
}
std::uint64_t Writer::messages_in_file() const {
  return impl_ ? impl_->messages : 0;
}

}  // namespace mwd::mcap
