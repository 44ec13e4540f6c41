// The MCAP reader and writer over memory: a buffer reads exactly as the file holding the same
// bytes (whole, cut short, damaged), the in-memory writer produces the file's bytes, and recovery
// from memory writes what recovery between files writes.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "mcap_test_util.hpp"
#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_recover.hpp"
#include "mwd/mcap/mcap_writer.hpp"

namespace mwd::mcap {
namespace {

using test::Bytes;
using test::ReadMessage;

WriterOptions zstd_options() {
  WriterOptions options;
  options.compression = Compression::kZstd;
  options.chunk_size = 4096;
  return options;
}

// Opens the bytes both ways and checks they give the same file description and messages.
void expect_same_as_file(const Bytes& bytes, const std::string& path, const std::string& label) {
  test::write_bytes(path, bytes);
  auto from_file = Reader::open(path);
  auto from_memory = Reader::open_memory(bytes.data(), bytes.size());
  ASSERT_EQ(from_memory.ok(), from_file.ok()) << label;
  if (!from_file.ok()) {
    EXPECT_EQ(from_memory.status().code(), from_file.status().code()) << label;
    return;
  }
  const FileInfo& a = from_file->info();
  const FileInfo& b = from_memory->info();
  EXPECT_EQ(b.message_count, a.message_count) << label;
  EXPECT_EQ(b.chunk_count, a.chunk_count) << label;
  EXPECT_EQ(b.has_summary, a.has_summary) << label;
  EXPECT_EQ(b.file_size, a.file_size) << label;
  EXPECT_EQ(b.channels.size(), a.channels.size()) << label;
  const auto file_messages = test::read_all(from_file.value());
  const auto memory_messages = test::read_all(from_memory.value());
  EXPECT_EQ(memory_messages, file_messages) << label;
  EXPECT_EQ(from_memory->problems(), from_file->problems()) << label;
}

class McapMemoryTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
};

TEST_F(McapMemoryTest, a_buffer_reads_as_the_file_of_the_same_bytes_whole_cut_and_damaged) {
  // GIVEN a file of 300 messages in chunks, flushed every 30
  const std::string path = dir_.file("sample.mcap");
  std::vector<ReadMessage> expected;
  (void)test::write_sample(path, zstd_options(), 300, 30, &expected);
  const Bytes whole = test::read_bytes(path);
  // WHEN the whole file, cuts of it and copies with one byte flipped are read from memory
  // THEN each reads as the file holding the same bytes
  expect_same_as_file(whole, dir_.file("copy.mcap"), "whole");
  auto whole_reader = Reader::open_memory(whole.data(), whole.size());
  ASSERT_TRUE(whole_reader.ok());
  EXPECT_EQ(test::read_all(whole_reader.value()), expected);
  for (std::size_t cut = 0; cut < whole.size(); cut += whole.size() / 17) {
    expect_same_as_file(Bytes(whole.begin(), whole.begin() + static_cast<long>(cut)),
                        dir_.file("cut.mcap"), "cut " + std::to_string(cut));
  }
  for (std::size_t at = 9; at < whole.size(); at += whole.size() / 13) {
    Bytes flipped = whole;
    flipped[at] ^= 0x5A;
    expect_same_as_file(flipped, dir_.file("flip.mcap"), "flip " + std::to_string(at));
  }
}

TEST_F(McapMemoryTest, bad_magic_in_memory_is_refused_as_not_mcap) {
  // GIVEN bytes that are not MCAP
  const Bytes text = {'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'};
  // WHEN they are opened from memory THEN open fails with kInvalidArgument
  auto reader = Reader::open_memory(text.data(), text.size());
  ASSERT_FALSE(reader.ok());
  EXPECT_EQ(reader.status().code(), core::StatusCode::kInvalidArgument);
  EXPECT_NE(reader.status().message().find("bad magic"), std::string::npos);
  auto empty = Reader::open_memory(nullptr, 0);
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("0 bytes, no magic"), std::string::npos);
}

TEST_F(McapMemoryTest, the_memory_writer_produces_the_bytes_of_the_file_writer) {
  // GIVEN the same messages written to a file and to memory
  const std::string path = dir_.file("written.mcap");
  WriterOptions options = zstd_options();
  options.compression = Compression::kNone;
  std::vector<ReadMessage> expected;
  (void)test::write_sample(path, options, 50, 0, &expected);
  Bytes memory;
  auto writer = Writer::open_memory(memory, options);
  ASSERT_TRUE(writer.ok()) << writer.status().message();
  std::vector<ReadMessage> from_memory;
  (void)test::write_sample_to(writer.value(), 50, 0, &from_memory);
  // THEN the messages are the same and so are the bytes, once the writer is closed
  EXPECT_EQ(from_memory, expected);
  EXPECT_EQ(memory, test::read_bytes(path));
}

TEST_F(McapMemoryTest, recovery_from_memory_writes_what_recovery_between_files_writes) {
  // GIVEN a file cut in its fourth chunk
  const std::string path = dir_.file("whole.mcap");
  const auto chunk_ends = test::write_sample(path, zstd_options(), 200, 20, nullptr);
  ASSERT_GE(chunk_ends.size(), 4U);
  const Bytes whole = test::read_bytes(path);
  const Bytes cut(whole.begin(),
                  whole.begin() + static_cast<long>((chunk_ends[2] + chunk_ends[3]) / 2));
  const std::string cut_path = dir_.file("cut.mcap");
  test::write_bytes(cut_path, cut);
  // WHEN it is recovered between files and from memory to memory
  const std::string out_path = dir_.file("recovered.mcap");
  auto to_file = recover(cut_path, out_path, zstd_options());
  Bytes out;
  auto to_memory = recover_memory(cut.data(), cut.size(), out, zstd_options());
  // THEN both report the same and write the same bytes: the three chunks before the cut
  ASSERT_TRUE(to_file.ok()) << to_file.status().message();
  ASSERT_TRUE(to_memory.ok()) << to_memory.status().message();
  EXPECT_EQ(to_memory->messages_recovered, 60U);
  EXPECT_EQ(to_memory->messages_recovered, to_file->messages_recovered);
  EXPECT_EQ(to_memory->chunks_lost, to_file->chunks_lost);
  EXPECT_EQ(out, test::read_bytes(out_path));
}

}  // namespace
}  // namespace mwd::mcap
