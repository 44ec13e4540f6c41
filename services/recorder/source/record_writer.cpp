#include "mwd/recorder/record_writer.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <utility>

namespace mwd::recorder {

std::string split_file_name(const std::string& path, unsigned index) {
  const std::filesystem::path p(path);
  char number[16];
  std::snprintf(number, sizeof number, "-%03u", index);
  std::filesystem::path name = p.parent_path() / (p.stem().string() + number);
  return name.string() + p.extension().string();
}

RecordWriter::RecordWriter(RecordWriterOptions options, std::vector<RecordTopic> topics)
    : options_(std::move(options)),
      topics_(std::move(topics)),
      sequences_(topics_.size(), 0),
      last_log_ns_(topics_.size(), 0),
      written_(topics_.size(), 0) {}

RecordWriter::~RecordWriter() {
  if (!closed_) (void)close();
}

core::Result<std::unique_ptr<RecordWriter>> RecordWriter::open(const RecordWriterOptions& options,
                                                               std::vector<RecordTopic> topics,
                                                               std::int64_t now_ns) {
  if (topics.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "no topics to record"};
  }
  if (options.path.empty()) {
    return core::Status{core::StatusCode::kInvalidArgument, "no output file"};
  }
  std::unique_ptr<RecordWriter> writer(new RecordWriter(options, std::move(topics)));
  if (auto status = writer->open_file(); !status.ok()) return status;
  writer->last_flush_ns_ = now_ns;
  return writer;
}

core::Status RecordWriter::open_file() {
  const bool split = options_.split_size_bytes > 0 || options_.split_duration_ns > 0;
  const std::string path =
      split ? split_file_name(options_.path, static_cast<unsigned>(files_.size())) : options_.path;
  mcap::WriterOptions mcap_options;
  mcap_options.profile = "";
  mcap_options.library = options_.library;
  mcap_options.compression = options_.compression;
  mcap_options.chunk_size = options_.chunk_size;
  mcap_options.crc = true;
  auto opened = mcap::Writer::open(path, mcap_options);
  if (!opened.ok()) return opened.status();
  auto writer = std::make_unique<mcap::Writer>(std::move(opened).value());
  // One schema per type, one channel per topic, all before the first message: a file cut
  // short still describes every channel it has messages of.
  std::map<std::string, std::uint16_t> schema_ids;
  channel_ids_.clear();
  for (const RecordTopic& topic : topics_) {
    auto known = schema_ids.find(topic.type_name);
    if (known == schema_ids.end()) {
      auto schema = writer->add_schema(topic.type_name, "omgidl", topic.idl);
      if (!schema.ok()) return schema.status();
      known = schema_ids.emplace(topic.type_name, *schema).first;
    }
    auto channel =
        writer->add_channel(known->second, topic.topic, "cdr", channel_metadata(topic.qos));
    if (!channel.ok()) return channel.status();
    channel_ids_.push_back(*channel);
  }
  // The schemas and channels reach the disk now, before any message.
  if (auto status = writer->flush(); !status.ok()) return status;
  writer_ = std::move(writer);
  files_.push_back(path);
  file_start_log_ns_ = -1;
  unflushed_ = false;
  return {};
}

core::Status RecordWriter::roll_if_due(std::int64_t log_time_ns) {
  bool due = false;
  if (options_.split_size_bytes > 0 && writer_->bytes_written() >= options_.split_size_bytes &&
      writer_->message_count() > 0) {
    due = true;
  }
  if (options_.split_duration_ns > 0 && file_start_log_ns_ >= 0 &&
      log_time_ns - file_start_log_ns_ >= options_.split_duration_ns) {
    due = true;
  }
  if (!due) return {};
  if (auto status = close_file(); !status.ok()) return status;
  return open_file();
}

core::Status RecordWriter::write(const ReceivedSample& sample) {
  if (closed_) return {core::StatusCode::kInvalidArgument, "the recording is closed"};
  if (sample.topic_index >= topics_.size()) {
    return {core::StatusCode::kInvalidArgument,
            "topic index " + std::to_string(sample.topic_index) + " is not recorded"};
  }
  if (!writer_) return {core::StatusCode::kIoError, "no open file (an earlier split failed)"};
  // Readers play a file in log-time order: a topic's log time must not run backwards in the
  // order its samples were taken, or the replay would swap them. Reception times can (a
  // sample with no reception time is stamped when taken, after a later one that has one).
  std::int64_t& last_log_ns = last_log_ns_[sample.topic_index];
  const std::int64_t log_ns = std::max(sample.reception_timestamp_ns, last_log_ns);
  last_log_ns = log_ns;
  if (auto status = roll_if_due(log_ns); !status.ok()) return status;
  if (file_start_log_ns_ < 0) file_start_log_ns_ = log_ns;
  mcap::MessageView message;
  message.channel_id = channel_ids_[sample.topic_index];
  message.sequence = sequences_[sample.topic_index];
  message.log_time_ns = static_cast<std::uint64_t>(log_ns);
  message.publish_time_ns = static_cast<std::uint64_t>(sample.source_timestamp_ns);
  message.data = sample.data.data();
  message.size = sample.data.size();
  if (auto status = writer_->write(message); !status.ok()) return status;
  ++sequences_[sample.topic_index];
  ++written_[sample.topic_index];
  unflushed_ = true;
  return {};
}

core::Status RecordWriter::tick(std::int64_t now_ns) {
  if (closed_ || !writer_) return {};
  if (!unflushed_ || now_ns - last_flush_ns_ < options_.flush_interval_ns) return {};
  last_flush_ns_ = now_ns;
  unflushed_ = false;
  return writer_->flush();
}

core::Status RecordWriter::close() {
  if (closed_) return {};
  closed_ = true;
  return close_file();
}

core::Status RecordWriter::close_file() {
  if (!writer_) return {};
  const std::uint64_t accepted = writer_->message_count();
  core::Status status = writer_->close();
  // A failed write leaves its chunk out of the file (the file itself still closes well).
  unwritten_ += accepted - writer_->messages_in_file();
  writer_.reset();
  return status;
}

std::uint64_t RecordWriter::written_total() const {
  return std::accumulate(written_.begin(), written_.end(), std::uint64_t{0});
}

}  // namespace mwd::recorder
