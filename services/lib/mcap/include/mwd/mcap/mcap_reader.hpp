#pragma once
// Reads an MCAP file. With a valid footer and summary (and matching summary CRC) it uses the
// chunk indexes and statistics; otherwise it scans the data section record by record, stopping
// cleanly at the first incomplete or unreadable record, and lists what it found in problems().
//
// What can fail: open returns kIoError (cannot open or map the file) or kInvalidArgument (not an
// MCAP file: bad leading magic). Damage inside the file (truncation, CRC mismatch, a chunk that
// does not decompress, garbage records) never fails open or read_messages: the damaged part is
// skipped and described, with byte offsets, in problems().
//
// The file is mapped read-only for the Reader's lifetime: it may grow meanwhile (a recorder still
// writing; the Reader sees it as it was at open) but must not shrink. open_memory reads a buffer
// the caller owns instead (not copied: it must outlive the Reader, unchanged), with the same
// checks and the same problems as the file would give. One thread at a time.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/mcap/mcap_types.hpp"

namespace mwd::mcap {

struct ChannelStats {
  std::uint16_t channel_id;
  std::uint64_t message_count;
};

struct FileInfo {
  std::string profile, library;
  std::uint64_t message_count = 0;
  std::uint64_t start_time_ns = 0, end_time_ns = 0;  // log times
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  std::uint64_t chunk_count = 0;
  std::map<std::string, std::uint64_t> compression_chunks;  // "" (none), "zstd", "lz4" -> chunks
  bool has_summary = false;           // false: built by a linear scan (file truncated or unindexed)
  std::vector<std::string> problems;  // every damage found, with byte offsets
  std::uint64_t file_size = 0;
};

struct ReadOptions {
  std::set<std::string> topics;  // empty = all
  std::uint64_t start_time_ns = 0;
  std::uint64_t end_time_ns = UINT64_MAX;  // log time [start,end)
};

class Reader {
 public:
  // Fails (kInvalidArgument/kIoError with a clear message) only for a file that is not MCAP
  // (bad magic) or cannot be opened; a truncated or damaged file opens, with problems listed.
  static core::Result<Reader> open(const std::string& path);
  // The same for an MCAP file held in memory; fails (kInvalidArgument) only for bad magic.
  static core::Result<Reader> open_memory(const std::uint8_t* data, std::size_t size);

  Reader(Reader&& other) noexcept;
  Reader& operator=(Reader&& other) noexcept;
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  ~Reader();

  // Fixed when open returns, except problems, to which read_messages appends what it finds.
  const FileInfo& info() const;

  // Visits messages in log-time order (ties: file order); returns false from visit to stop.
  // A chunk with a CRC mismatch or that cannot be decompressed is skipped and reported in
  // problems; every other message is still visited. The schema pointer is null for a channel
  // without schema. Chunks whose time ranges overlap are decoded together to merge them, so
  // memory grows with the overlap (one chunk for a time-ordered recording). Fails only with
  // kInvalidArgument for a null visit function.
  core::Status read_messages(
      const ReadOptions& options,
      const std::function<bool(const MessageView&, const Channel&, const Schema*)>& visit);

  const std::vector<std::string>& problems() const;

  // What the last read_messages call decoded and skipped (damaged chunks), and how many chunk
  // records the file cuts off before their end (a linear scan finds at most one).
  std::uint64_t chunks_read() const;
  std::uint64_t chunks_skipped() const;
  std::uint64_t incomplete_chunks() const;

  struct Impl;

 private:
  explicit Reader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::mcap
