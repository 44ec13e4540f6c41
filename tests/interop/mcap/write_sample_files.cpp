// Writes the interop sample files with mwd::mcap: one per compression (zstd, lz4, none), each
// with the same known schemas, channels and messages, so that an independent reader can check
// every value. The values here and in check_with_mcap_core.mjs must agree.
//
// Usage: mcap_write_sample_files DIR   (writes DIR/sample_{zstd,lz4,none}.mcap; exit 1 on error)
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_writer.hpp"

namespace {

constexpr std::uint32_t kMessages = 6000;
constexpr std::uint64_t kStartNs = 1765700000000000000ULL;  // 2025-12-14T08:13:20Z
constexpr std::uint64_t kChunkSize = 16 * 1024;

int write_one(const std::string& path, mwd::mcap::Compression compression) {
  using namespace mwd::mcap;
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = kChunkSize;
  auto opened = Writer::open(path, options);
  if (!opened.ok()) {
    std::fprintf(stderr, "%s\n", opened.status().message().c_str());
    return 1;
  }
  Writer& w = opened.value();
  const auto raw = w.add_schema("mwd::idl::RawSample", "omgidl",
                                "module mwd { module idl { struct RawSample { @key string tool_id; "
                                "unsigned long sequence; }; }; };");
  const auto att = w.add_schema("mwd::idl::AttitudeSolution", "omgidl",
                                "module mwd { module idl { struct AttitudeSolution { @key string "
                                "tool_id; double inclination_deg; }; }; };");
  if (!raw.ok() || !att.ok()) return 1;
  const std::string qos_reliable =
      "reliability: true\ndurability: false\nownership: false\nkeyed: true\n";
  const std::string qos_latest =
      "reliability: true\ndurability: true\nownership: false\nkeyed: true\n";
  const auto c1 =
      w.add_channel(*raw, "mwd/raw_sample", "cdr",
                    {{"qos", qos_reliable}, {"partitions", ""}, {"ros2-types", "false"}});
  const auto c2 =
      w.add_channel(*att, "mwd/attitude", "cdr",
                    {{"qos", qos_latest}, {"partitions", "rig:site1;"}, {"ros2-types", "false"}});
  const auto c3 = w.add_channel(0, "mwd/health", "cdr", {});
  if (!c1.ok() || !c2.ok() || !c3.ok()) return 1;
  const std::uint16_t channels[3] = {*c1, *c2, *c3};

  std::vector<std::uint8_t> data;
  for (std::uint32_t i = 0; i < kMessages; ++i) {
    // Payload: 16 + i % 100 bytes, byte k = (i * 31 + k * 7) mod 256.
    data.resize(16 + i % 100);
    for (std::size_t k = 0; k < data.size(); ++k) {
      data[k] = static_cast<std::uint8_t>((i * 31U + k * 7U) & 0xFFU);
    }
    MessageView m;
    m.channel_id = channels[i % 3];
    m.sequence = i;
    m.log_time_ns = kStartNs + 1000ULL * i;
    m.publish_time_ns = m.log_time_ns - 50;
    m.data = data.data();
    m.size = data.size();
    const auto s = w.write(m);
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 1;
    }
  }
  const auto s = w.close();
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  std::printf("wrote %s (%u messages)\n", path.c_str(), kMessages);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::fprintf(stderr, "cannot create %s: %s\n", dir.c_str(), ec.message().c_str());
    return 1;
  }
  int rc = 0;
  rc |= write_one(dir + "/sample_zstd.mcap", mwd::mcap::Compression::kZstd);
  rc |= write_one(dir + "/sample_lz4.mcap", mwd::mcap::Compression::kLz4);
  rc |= write_one(dir + "/sample_none.mcap", mwd::mcap::Compression::kNone);
  return rc;
}
