#pragma once
// Shared by the MCAP tests: whole-file bytes, an independent bitwise CRC-32
// and an independent little-endian record walker (not the library's), and a sample writer.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_writer.hpp"
#include "mwd/test/temp_dir.hpp"

namespace mwd::mcap::test {

using Bytes = std::vector<std::uint8_t>;

using mwd::test::TempDir;

inline Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write_bytes(const std::string& path, const Bytes& bytes, std::size_t n) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
}
inline void write_bytes(const std::string& path, const Bytes& bytes) {
  write_bytes(path, bytes, bytes.size());
}

// Bit by bit, the definition itself: independent of the library's table-driven CRC.
inline std::uint32_t reference_crc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320U & (0U - (c & 1U)));
  }
  return ~c;
}

inline std::uint64_t le(const Bytes& b, std::size_t at, int width) {
  std::uint64_t v = 0;
  for (int i = width - 1; i >= 0; --i) v = (v << 8) | b.at(at + static_cast<std::size_t>(i));
  return v;
}

struct RawRecord {
  std::uint8_t opcode;
  std::size_t offset;    // of the opcode
  std::uint64_t length;  // content bytes
};

// The records from `from` up to `to` (or the end), as the spec lays them out.
inline std::vector<RawRecord> walk_records(const Bytes& b, std::size_t from, std::size_t to) {
  std::vector<RawRecord> out;
  std::size_t pos = from;
  while (pos + 9 <= to) {
    RawRecord r{b[pos], pos, le(b, pos + 1, 8)};
    if (r.length > to - pos - 9) break;
    out.push_back(r);
    pos += 9 + r.length;
  }
  return out;
}

struct WrittenMessage {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  std::string topic;
  Bytes data;
};

struct ReadMessage {
  std::uint32_t sequence;
  std::uint64_t log_time_ns, publish_time_ns;
  std::string topic, schema_name;
  Bytes data;
  bool operator==(const ReadMessage& o) const {
    return sequence == o.sequence && log_time_ns == o.log_time_ns &&
           publish_time_ns == o.publish_time_ns && topic == o.topic && data == o.data &&
           schema_name == o.schema_name;
  }
};

inline std::vector<ReadMessage> read_all(Reader& reader, const ReadOptions& options = {}) {
  std::vector<ReadMessage> out;
  core::Status s =
      reader.read_messages(options, [&](const MessageView& m, const Channel& ch, const Schema* sc) {
        out.push_back({m.sequence, m.log_time_ns, m.publish_time_ns, ch.topic,
                       sc != nullptr ? sc->name : "", Bytes(m.data, m.data + m.size)});
        return true;
      });
  EXPECT_TRUE(s.ok()) << s.message();
  return out;
}

// Payload i: a size and contents that vary with i, so a mix-up shows.
inline Bytes payload(std::uint32_t i, std::size_t size) {
  Bytes b(size);
  for (std::size_t k = 0; k < size; ++k)
    b[k] = static_cast<std::uint8_t>((i * 31U + k * 7U) & 0xFFU);
  return b;
}

// Writes `count` messages round-robin on the topics /a (schema A), /b (schema A), /c (schema B),
// log time 1000 + 10 i, publish time log - 3, flushed every `flush_every` messages. Returns the
// offsets bytes_written() reported after each flush (the end of each complete chunk).
// write_sample_to writes them with a writer the caller opened (and closes it).
inline std::vector<std::uint64_t> write_sample_to(Writer& w, std::uint32_t count,
                                                  std::uint32_t flush_every,
                                                  std::vector<ReadMessage>* expected) {
  const std::uint16_t a = *w.add_schema("mwd::idl::RawSample", "omgidl", "struct RawSample {};");
  const std::uint16_t b = *w.add_schema("mwd::idl::Attitude", "omgidl", "struct Attitude {};");
  const std::uint16_t ch[3] = {
      *w.add_channel(a, "/a", "cdr", {{"qos", "reliability: true"}}),
      *w.add_channel(a, "/b", "cdr", {}),
      *w.add_channel(b, "/c", "cdr", {{"ros2-types", "false"}, {"partitions", ""}}),
  };
  const char* topics[3] = {"/a", "/b", "/c"};
  const char* schemas[3] = {"mwd::idl::RawSample", "mwd::idl::RawSample", "mwd::idl::Attitude"};
  std::vector<std::uint64_t> flushes;
  for (std::uint32_t i = 0; i < count; ++i) {
    const Bytes data = payload(i, 20 + (i % 50));
    MessageView m;
    m.channel_id = ch[i % 3];
    m.sequence = i;
    m.log_time_ns = 1000 + 10ULL * i;
    m.publish_time_ns = m.log_time_ns - 3;
    m.data = data.data();
    m.size = data.size();
    EXPECT_TRUE(w.write(m).ok());
    if (expected != nullptr) {
      expected->push_back(
          {i, m.log_time_ns, m.publish_time_ns, topics[i % 3], schemas[i % 3], data});
    }
    if (flush_every > 0 && (i + 1) % flush_every == 0) {
      EXPECT_TRUE(w.flush().ok());
      flushes.push_back(w.bytes_written());
    }
  }
  EXPECT_TRUE(w.close().ok());
  return flushes;
}

inline std::vector<std::uint64_t> write_sample(const std::string& path,
                                               const WriterOptions& options, std::uint32_t count,
                                               std::uint32_t flush_every,
                                               std::vector<ReadMessage>* expected) {
  auto writer = Writer::open(path, options);
  EXPECT_TRUE(writer.ok()) << writer.status().message();
  if (!writer.ok()) return {};
  return write_sample_to(writer.value(), count, flush_every, expected);
}

}  // namespace mwd::mcap::test
