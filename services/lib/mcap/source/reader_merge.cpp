#include "reader_impl.hpp"

#include <algorithm>

#include "record_layout.hpp"

namespace mwd::mcap {

using core::Status;
using core::StatusCode;
using detail::Cursor;
using detail::hex2;
using detail::hex8;

Status Reader::Impl::read(
    const ReadOptions& options,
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
          entries.push_back({detail::message_log_time(rec + detail::kRecordPrefix), off, 0,
                             rec + detail::kRecordPrefix, detail::record_content_length(rec)});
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
        entries.push_back({detail::message_log_time(m), c.offset, at, m, length});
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
      const detail::MessageHeader header = detail::load_message_header(e.record);
      MessageView view;
      view.channel_id = header.channel_id;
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
      view.sequence = header.sequence;
      view.log_time_ns = e.log_time;
      view.publish_time_ns = header.publish_time;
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

}  // namespace mwd::mcap
