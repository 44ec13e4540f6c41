// mwd-mcap as a real process: info (text and JSON), cat, recover, and their exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "mcap_test_util.hpp"
#include "mwd/test/process.hpp"

namespace mwd::mcap {
namespace {

using mwd::test::run_process;

class McapCliTest : public ::testing::Test {
 protected:
  test::TempDir dir_;
  const std::string tool_ = MWD_MCAP_TOOL;
};

TEST_F(McapCliTest, info_prints_counts_channels_and_times) {
  // GIVEN a sample file of 90 messages (log times 1000 .. 1890 ns)
  const std::string path = dir_.file("s.mcap");
  test::write_sample(path, WriterOptions{}, 90, 30, nullptr);
  // WHEN info runs
  const auto r = run_process({tool_, "info", path});
  // THEN it exits 0 and prints the counts, the compression and each channel
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("messages:     90"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("chunks:       3 (zstd: 3)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("start:        1970-01-01T00:00:00.000001000Z (1000 ns)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("duration:     0.000000890 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[3] /c"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("schema:   mwd::idl::Attitude (omgidl)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("qos: reliability: true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems:     0"), std::string::npos) << r.out;
}

TEST_F(McapCliTest, info_json_is_parseable_and_complete) {
  // GIVEN a sample file written with lz4
  const std::string path = dir_.file("s.mcap");
  WriterOptions o;
  o.compression = Compression::kLz4;
  test::write_sample(path, o, 30, 0, nullptr);
  // WHEN info --json runs
  const auto r = run_process({tool_, "info", path, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // THEN the JSON carries the same facts
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["message_count"], 30);
  EXPECT_EQ(j["indexed"], true);
  EXPECT_EQ(j["chunk_compression"]["lz4"], 1);
  ASSERT_EQ(j["channels"].size(), 3U);
  EXPECT_EQ(j["channels"][1]["topic"], "/b");
  EXPECT_EQ(j["channels"][1]["message_count"], 10);
  EXPECT_EQ(j["channels"][1]["schema_name"], "mwd::idl::RawSample");
  EXPECT_EQ(j["end_time_ns"], 1290);
  EXPECT_TRUE(j["problems"].empty());
}

TEST_F(McapCliTest, info_on_a_truncated_file_lists_problems_and_exits_zero) {
  // GIVEN a file cut after its second chunk
  const std::string path = dir_.file("s.mcap");
  const auto ends = test::write_sample(path, WriterOptions{}, 90, 30, nullptr);
  test::write_bytes(path, test::read_bytes(path), ends[1] + 5);
  // WHEN info runs
  const auto r = run_process({tool_, "info", path});
  // THEN it exits 0, reports the linear scan, 60 messages and the truncation
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("no (read by a linear scan)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("messages:     60"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("file ends inside a record header at offset " + std::to_string(ends[1])),
            std::string::npos)
      << r.out;
}

TEST_F(McapCliTest, info_verify_lists_a_chunk_with_a_bad_crc) {
  // GIVEN an uncompressed file whose second chunk has one byte flipped
  const std::string path = dir_.file("s.mcap");
  WriterOptions o;
  o.compression = Compression::kNone;
  const auto ends = test::write_sample(path, o, 90, 30, nullptr);
  auto bytes = test::read_bytes(path);
  bytes[ends[0] + 100] ^= 0x01;
  test::write_bytes(path, bytes);
  // WHEN info runs with and without --verify
  const auto plain = run_process({tool_, "info", path});
  const auto verified = run_process({tool_, "info", path, "--verify"});
  // THEN both exit 0; only --verify decodes the chunks and names the damaged one
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_NE(plain.out.find("problems:     0"), std::string::npos) << plain.out;
  EXPECT_EQ(verified.exit_code, 0);
  EXPECT_NE(verified.out.find("chunk at offset " + std::to_string(ends[0]) + ": CRC mismatch"),
            std::string::npos)
      << verified.out;
}

TEST_F(McapCliTest, info_on_a_file_that_is_not_mcap_exits_two) {
  // GIVEN a text file
  const std::string path = dir_.file("x.txt");
  const std::string text = "hello, world\n";
  test::write_bytes(path, test::Bytes(text.begin(), text.end()));
  // WHEN info runs
  const auto r = run_process({tool_, "info", path});
  // THEN it exits 2 with a clear message
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an MCAP file"), std::string::npos) << r.err;
}

TEST_F(McapCliTest, recover_writes_a_valid_file_and_reports_counts) {
  // GIVEN a file cut inside its third chunk
  const std::string path = dir_.file("s.mcap");
  const auto ends = test::write_sample(path, WriterOptions{}, 90, 30, nullptr);
  test::write_bytes(path, test::read_bytes(path), ends[1] + 40);
  const std::string out = dir_.file("fixed.mcap");
  // WHEN recover runs with lz4
  const auto r = run_process({tool_, "recover", path, out, "--compression", "lz4"});
  // THEN it exits 0, reports 60 messages, and the output is valid and indexed
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("recovered 60 messages from 2 chunks"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 chunks lost"), std::string::npos) << r.out;
  auto reader = Reader::open(out);
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader->info().has_summary);
  EXPECT_TRUE(reader->problems().empty());
  EXPECT_EQ(reader->info().compression_chunks.at("lz4"), 1U);
  EXPECT_EQ(reader->info().message_count, 60U);
}

TEST_F(McapCliTest, recover_rejects_a_bad_compression_and_a_non_mcap_input) {
  const std::string path = dir_.file("x.txt");
  test::write_bytes(path, test::Bytes{'n', 'o', 'p', 'e'});
  EXPECT_EQ(
      run_process({tool_, "recover", path, dir_.file("o.mcap"), "--compression", "gzip"}).exit_code,
      2);
  const auto r = run_process({tool_, "recover", path, dir_.file("o.mcap")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an MCAP file"), std::string::npos) << r.err;
}

TEST_F(McapCliTest, cat_prints_one_line_per_message_of_the_chosen_topics) {
  // GIVEN a sample file of 9 messages on /a, /b, /c
  const std::string path = dir_.file("s.mcap");
  test::write_sample(path, WriterOptions{}, 9, 0, nullptr);
  // WHEN cat runs for /b
  const auto r = run_process({tool_, "cat", path, "--topic", "/b"});
  // THEN it prints messages 1, 4, 7: log time, topic, sequence, size, first bytes
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const auto p1 = test::payload(1, 21);
  char hex[40] = {0};
  for (int i = 0; i < 16; ++i)
    std::snprintf(hex + 2 * i, 3, "%02x", p1[static_cast<std::size_t>(i)]);
  const std::string first = std::string("1010 /b 1 21 ") + hex + "\n";
  EXPECT_EQ(r.out.substr(0, first.size()), first);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);
  EXPECT_NE(r.out.find("1070 /b 7 27 "), std::string::npos) << r.out;
}

TEST_F(McapCliTest, prints_help_and_version) {
  const auto v = run_process({tool_, "--version"});
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out, std::string("mwd-mcap ") + MWD_VERSION + "\n");
  const auto h = run_process({tool_, "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("recover"), std::string::npos);
  EXPECT_EQ(run_process({tool_}).exit_code, 2);  // a subcommand is required
}

}  // namespace
}  // namespace mwd::mcap
