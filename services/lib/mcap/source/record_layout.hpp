#pragma once
// Where the fixed fields of MCAP records sit (https://mcap.dev/spec), read by name instead of by
// byte offset. Each reader takes a pointer its caller has bounds-checked: a record prefix needs
// kRecordPrefix bytes, a Message's content kMessageFixed, a Footer's content kFooterContent.

#include <cstdint>

#include "byte_io.hpp"

namespace mwd::mcap::detail {

// Record: opcode u8, content length u64, content.
inline constexpr std::size_t kRecordLengthAt = 1;

inline std::uint64_t record_content_length(const std::uint8_t* record) {
  return load_u64(record + kRecordLengthAt);
}

// Message content: channel_id u16, sequence u32, log_time u64, publish_time u64, data.
inline constexpr std::size_t kMessageChannelIdAt = 0;
inline constexpr std::size_t kMessageSequenceAt = kMessageChannelIdAt + 2;
inline constexpr std::size_t kMessageLogTimeAt = kMessageSequenceAt + 4;
inline constexpr std::size_t kMessagePublishTimeAt = kMessageLogTimeAt + 8;
static_assert(kMessagePublishTimeAt + 8 == kMessageFixed);

struct MessageHeader {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time;
  std::uint64_t publish_time;
};

inline std::uint16_t message_channel_id(const std::uint8_t* content) {
  return load_u16(content + kMessageChannelIdAt);
}
inline std::uint64_t message_log_time(const std::uint8_t* content) {
  return load_u64(content + kMessageLogTimeAt);
}
inline MessageHeader load_message_header(const std::uint8_t* content) {
  return {message_channel_id(content), load_u32(content + kMessageSequenceAt),
          message_log_time(content), load_u64(content + kMessagePublishTimeAt)};
}

// Footer content: summary_start u64, summary_offset_start u64, summary_crc u32. The CRC covers
// the summary section up to and including summary_offset_start.
inline constexpr std::size_t kFooterSummaryStartAt = 0;
inline constexpr std::size_t kFooterSummaryOffsetStartAt = kFooterSummaryStartAt + 8;
inline constexpr std::size_t kFooterSummaryCrcAt = kFooterSummaryOffsetStartAt + 8;
static_assert(kFooterSummaryCrcAt + 4 == kFooterContent);

struct FooterFields {
  std::uint64_t summary_start;
  std::uint64_t summary_offset_start;
  std::uint32_t summary_crc;
};

inline FooterFields load_footer(const std::uint8_t* content) {
  return {load_u64(content + kFooterSummaryStartAt),
          load_u64(content + kFooterSummaryOffsetStartAt), load_u32(content + kFooterSummaryCrcAt)};
}

}  // namespace mwd::mcap::detail
