#pragma once
// Writes an indexed, chunked MCAP file: Header, chunks (each followed by its MessageIndex
// records), DataEnd with the data section CRC, then a summary section (schemas, channels,
// statistics, chunk indexes), summary offsets, Footer and the closing magic.
//
// Schema and Channel records go straight into the data section when added (outside chunks), and
// every chunk is handed to the OS (fflush) with its message indexes as soon as it ends, so a
// process killed at any point leaves a file whose ended chunks a Reader still reads.
//
// What can fail: open (kIoError: the file cannot be created), add_schema/add_channel
// (kInvalidArgument: unknown schema id, more than 65535 ids), write (kInvalidArgument: unknown
// channel; kIoError: the disk write failed), flush/close (kIoError). After a kIoError the writer
// stays in that failed state and every later call returns the same error.
//
// A full disk: a file writer holds the space of the next chunk and of the summary ahead of the
// end (fallocate, KEEP_SIZE; released at close), so ENOSPC refuses a chunk before any of it is
// written. close() after any failure still ends the file well: the data section at the last
// whole record, then the summary of what the file holds (or, if even that cannot be written,
// the file cut back to its last whole chunk, which a Reader reads unindexed); it returns the
// failure, saying which. messages_in_file() is then what the file holds.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/mcap/mcap_types.hpp"

namespace mwd::mcap {

struct WriterOptions {
  std::string profile = "";
  std::string library = "mwd";
  Compression compression = Compression::kZstd;
  std::uint64_t chunk_size = 1 << 20;  // bytes of uncompressed records per chunk
  bool crc = true;                     // chunk, data section and summary CRCs (0 when off)
  int zstd_level = 1;                  // a recorder wants speed more than the last percent
};

class Writer {  // movable, not copyable
 public:
  static core::Result<Writer> open(const std::string& path, const WriterOptions& options);
  // The same file built in memory: `out` receives every byte when close() succeeds (and must
  // outlive the Writer). Fails (kIoError) only when no memory stream
  // can be opened.
  static core::Result<Writer> open_memory(std::vector<std::uint8_t>& out,
                                          const WriterOptions& options);

  Writer(Writer&& other) noexcept;
  Writer& operator=(Writer&& other) noexcept;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // closes if still open (errors ignored)

  // Returns the new schema's id (1, 2, ...). Schema records are written at once, so a file cut
  // short still describes every channel before its messages.
  core::Result<std::uint16_t> add_schema(const std::string& name, const std::string& encoding,
                                         const std::string& data);
  // schema_id 0 means no schema; any other id must come from add_schema (kInvalidArgument).
  core::Result<std::uint16_t> add_channel(std::uint16_t schema_id, const std::string& topic,
                                          const std::string& message_encoding,
                                          const std::map<std::string, std::string>& metadata);

  core::Status write(const MessageView& message);  // kInvalidArgument: unknown channel

  // Ends the current chunk, writes it AND its message indexes to disk (fflush), so a SIGKILL
  // after flush loses nothing before it.
  core::Status flush();

  // Last chunk, DataEnd, summary (schemas, channels, statistics, chunk indexes), summary
  // offsets, footer, magic. Closing twice is a no-op.
  core::Status close();

  // File size so far (for splitting by size): everything handed to the file, not the records of
  // the open chunk (at most chunk_size bytes before compression).
  std::uint64_t bytes_written() const;
  std::uint64_t message_count() const;     // written, the open chunk's included
  std::uint64_t messages_in_file() const;  // in chunks written whole

  struct Impl;

 private:
  explicit Writer(std::unique_ptr<Impl> impl);
  static core::Result<Writer> start(std::unique_ptr<Impl> impl);  // writes the Header
  std::unique_ptr<Impl> impl_;
};

}  // namespace mwd::mcap
