#pragma once
// Writes received samples to MCAP files as eProsima DDS Record & Replay does: one schema per
// type (encoding "omgidl", data = the IDL text), one channel per topic (encoding "cdr", QoS in
// the metadata), log time = reception time (raised to the topic's previous log time where
// reception times run backwards, so a replay keeps the order taken), publish time = source time,
// Message.sequence = a per-channel counter that runs on across split files. A chunk is flushed to
// disk at least every flush_interval, so a recorder killed without warning loses at most that much.
//
// Splitting: with split_size_bytes or split_duration_ns set, the files are
// <stem>-000<ext>, <stem>-001<ext>, ...; each file carries every schema and channel.
//
// What can fail: open (kIoError: the file cannot be created; kInvalidArgument: no topics),
// write (kInvalidArgument: topic index out of range; kIoError: the disk write failed), tick and
// close (kIoError). After a failed write (a full disk) the file still closes valid, with the
// chunks written before (mcap::Writer::close). Not thread-safe: one thread drives it
// (RecordQueue does).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"
#include "mwd/mcap/mcap_writer.hpp"
#include "mwd/recorder/channel_qos.hpp"
#include "mwd/recorder/received_sample.hpp"

namespace mwd::recorder {

struct RecordTopic {
  std::string topic;      // the DDS topic name
  std::string type_name;  // the DDS type name (the schema name)
  std::string idl;        // the schema data
  ChannelQos qos;
};

struct RecordWriterOptions {
  std::string path;  // the output; with splitting, the base of the numbered names
  mcap::Compression compression = mcap::Compression::kZstd;
  std::uint64_t chunk_size = 1 << 20;
  std::uint64_t split_size_bytes = 0;  // 0: no split by size
  std::int64_t split_duration_ns = 0;  // 0: no split by duration (log time)
  std::int64_t flush_interval_ns = 1'000'000'000;
  std::string library = "mwd-record";
};

// "<stem>-<index, 3 digits><ext>" ("rig.mcap", 2 -> "rig-002.mcap").
std::string split_file_name(const std::string& path, unsigned index);

class RecordWriter {
 public:
  static core::Result<std::unique_ptr<RecordWriter>> open(const RecordWriterOptions& options,
                                                          std::vector<RecordTopic> topics,
                                                          std::int64_t now_ns);
  ~RecordWriter();
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  core::Status write(const ReceivedSample& sample);
  // Flushes the open chunk when the last flush is flush_interval old (now on any clock that
  // was also given to open; the recorder uses the monotonic one).
  core::Status tick(std::int64_t now_ns);
  core::Status close();

  const std::vector<std::string>& files() const { return files_; }
  std::uint64_t written(std::size_t topic_index) const { return written_.at(topic_index); }
  std::uint64_t written_total() const;
  // Of those, the ones that are not in a file: taken, but their chunk failed (a full disk).
  std::uint64_t unwritten() const { return unwritten_; }
  std::size_t topic_count() const { return topics_.size(); }

 private:
  RecordWriter(RecordWriterOptions options, std::vector<RecordTopic> topics);
  core::Status open_file();
  core::Status roll_if_due(std::int64_t log_time_ns);
  core::Status close_file();

  RecordWriterOptions options_;
  std::vector<RecordTopic> topics_;
  std::unique_ptr<mcap::Writer> writer_;
  std::vector<std::uint16_t> channel_ids_;
  std::vector<std::uint32_t> sequences_;
  std::vector<std::int64_t> last_log_ns_;  // per topic: log times never run backwards
  std::vector<std::uint64_t> written_;
  std::vector<std::string> files_;
  std::int64_t file_start_log_ns_ = -1;  // log time of the current file's first message
  std::int64_t last_flush_ns_ = 0;
  bool unflushed_ = false;
  bool closed_ = false;
  std::uint64_t unwritten_ = 0;
};

}  // namespace mwd::recorder
