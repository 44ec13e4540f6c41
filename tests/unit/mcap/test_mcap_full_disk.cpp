// The MCAP writer on a real full file system (a small tmpfs): the chunk the disk refuses is
// reported and left out, and close() still ends the file with its summary, so the file opens
// indexed, undamaged, with every message of the chunks written before; the space it held ahead
// of the end is given back at close.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_writer.hpp"
#include "mwd/test/small_fs.hpp"

namespace mwd::mcap {
namespace {

// Writes 1 KiB messages in 16 KiB chunks (a flush every 8), filling the disk after fill_after of
// them, until the disk refuses one; then closes.
struct Filled {
  std::uint64_t handed = 0;
  core::Status failure;
  std::uint64_t in_file = 0;
  core::Status closed;
};

Filled write_until_full(const std::string& path, test::SmallFs& fs, std::uint64_t fill_after) {
  WriterOptions options;
  options.compression = Compression::kNone;  // incompressible sizes: the disk fills predictably
  options.chunk_size = 16 << 10;
  auto opened = Writer::open(path, options);
  EXPECT_TRUE(opened.ok()) << opened.status().message();
  Filled out;
  if (!opened.ok()) return out;
  Writer writer = std::move(opened).value();
  auto schema = writer.add_schema("Blob", "omgidl", "struct Blob { sequence<octet> b; };");
  auto channel = writer.add_channel(*schema, "blobs", "cdr", {});
  std::vector<std::uint8_t> payload(1024);
  for (std::uint32_t seq = 0; seq < 1'000'000 && out.failure.ok(); ++seq) {
    if (seq == fill_after) fs.fill();
    for (std::size_t i = 0; i < payload.size(); ++i) {
      payload[i] = static_cast<std::uint8_t>((seq * 7 + i * 13) & 0xff);
    }
    MessageView m;
    m.channel_id = *channel;
    m.sequence = seq;
    m.log_time_ns = 1000 + seq;
    m.publish_time_ns = 1000 + seq;
    m.data = payload.data();
    m.size = payload.size();
    out.failure = writer.write(m);
    if (out.failure.ok()) ++out.handed;
    if (out.failure.ok() && seq % 8 == 7) out.failure = writer.flush();
  }
  out.closed = writer.close();
  out.in_file = writer.messages_in_file();
  return out;
}

TEST(McapFullDisk, a_file_on_a_disk_that_fills_closes_indexed_with_every_whole_chunk) {
  // GIVEN a writer on a 1 MiB tmpfs that another file fills after 200 messages
  test::SmallFs fs(1 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  const std::string path = fs.file("rec.mcap");
  // WHEN it writes on until the disk refuses a chunk
  const Filled f = write_until_full(path, fs, 200);
  // THEN the failure is the disk's, and close says the file is closed with its summary
  ASSERT_FALSE(f.failure.ok());
  EXPECT_NE(f.failure.message().find("No space left on device"), std::string::npos)
      << f.failure.message();
  ASSERT_FALSE(f.closed.ok());
  EXPECT_NE(f.closed.message().find("closed with its summary"), std::string::npos)
      << f.closed.message();
  EXPECT_GE(f.in_file, 200u);
  EXPECT_LT(f.in_file, f.handed + 1);
  // AND the file opens indexed and undamaged, its statistics what it holds
  auto opened = Reader::open(path);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  Reader reader = std::move(opened).value();
  EXPECT_TRUE(reader.info().has_summary);
  EXPECT_TRUE(reader.info().problems.empty());
  EXPECT_EQ(reader.info().message_count, f.in_file);
  // AND it holds messages 0..n-1, each whole, n all the messages of the chunks written
  std::uint32_t next = 0;
  bool intact = true;
  ASSERT_TRUE(reader
                  .read_messages({},
                                 [&](const MessageView& m, const Channel&, const Schema*) {
                                   intact = intact && m.sequence == next && m.size == 1024 &&
                                            m.data[5] == ((m.sequence * 7 + 5 * 13) & 0xff);
                                   ++next;
                                   return true;
                                 })
                  .ok());
  EXPECT_TRUE(intact);
  EXPECT_EQ(next, f.in_file);
  EXPECT_TRUE(reader.info().problems.empty());
  // AND no space is held beyond the end: the file's blocks are its size, rounded to pages
  const auto size = std::filesystem::file_size(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_LE(static_cast<std::uint64_t>(st.st_blocks) * 512, (size + 4095) / 4096 * 4096);
}

TEST(McapFullDisk, a_file_that_cannot_be_begun_on_a_full_disk_is_refused_and_not_left) {
  test::SmallFs fs(1 << 20);
  ASSERT_TRUE(fs.ok()) << fs.error();
  fs.fill();
  const std::string path = fs.file("rec.mcap");
  auto writer = Writer::open(path, WriterOptions{});
  ASSERT_FALSE(writer.ok());
  EXPECT_NE(writer.status().message().find("No space left on device"), std::string::npos)
      << writer.status().message();
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace mwd::mcap
