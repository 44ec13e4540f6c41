// mwd-mcap: information about an MCAP recording, its messages one per line, and recovery of a
// truncated or damaged file into a valid indexed one.
#include <cinttypes>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "mwd/mcap/mcap_reader.hpp"
#include "mwd/mcap/mcap_recover.hpp"
#include "mwd/service/cli_app.hpp"

namespace {

constexpr const char* kDescription =
    R"(Inspects, prints and recovers MCAP recordings.

  info FILE [--json] [--verify]  what the file holds: profile, times, channels, counts, damage
  cat FILE [--topic T]...        one line per message: log time (ns), topic, sequence, size,
                                 first bytes in hex
  recover IN OUT [--compression zstd|lz4|none]
                                 rewrites every readable message into a valid indexed file

A truncated or damaged file is still read: what cannot be read is listed under problems.)";

const std::vector<mwd::service::ExitCodeNote> kNotes{
    {mwd::service::kExitOk, "also when problems were found"},
    {mwd::service::kExitFailure, "a file could not be read or written"},
    {mwd::service::kExitUsage, "or a file that is not MCAP"}};

int exit_code_for(const mwd::core::Status& s) {
  return s.code() == mwd::core::StatusCode::kIoError ? mwd::service::kExitFailure
                                                     : mwd::service::kExitUsage;
}

// ns since the Unix epoch as ISO-8601 UTC with nanoseconds.
std::string iso8601(std::uint64_t ns) {
  const std::time_t seconds = static_cast<std::time_t>(ns / 1000000000ULL);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%S", &tm);
  char out[64];
  std::snprintf(out, sizeof(out), "%s.%09" PRIu64 "Z", date,
                static_cast<std::uint64_t>(ns % 1000000000ULL));
  return out;
}

std::string human_size(std::uint64_t bytes) {
  char out[64];
  if (bytes >= (1ULL << 30)) {
    std::snprintf(out, sizeof(out), "%.2f GiB", static_cast<double>(bytes) / (1ULL << 30));
  } else if (bytes >= (1ULL << 20)) {
    std::snprintf(out, sizeof(out), "%.2f MiB", static_cast<double>(bytes) / (1ULL << 20));
  } else if (bytes >= 1024) {
    std::snprintf(out, sizeof(out), "%.2f KiB", static_cast<double>(bytes) / 1024.0);
  } else {
    std::snprintf(out, sizeof(out), "%" PRIu64 " B", bytes);
  }
  return out;
}

std::string compression_label(const std::string& name) {
  return name.empty() ? "none" : name;
}

const mwd::mcap::Schema* find_schema(const mwd::mcap::FileInfo& info, std::uint16_t id) {
  for (const auto& s : info.schemas) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

std::uint64_t count_of(const mwd::mcap::FileInfo& info, std::uint16_t channel_id) {
  auto it = info.channel_message_counts.find(channel_id);
  return it == info.channel_message_counts.end() ? 0 : it->second;
}

void print_info_text(const std::string& path, const mwd::mcap::FileInfo& info) {
  const std::uint64_t duration = info.end_time_ns - info.start_time_ns;
  std::printf("path:         %s\n", path.c_str());
  std::printf("size:         %s (%" PRIu64 " bytes)\n", human_size(info.file_size).c_str(),
              info.file_size);
  std::printf("profile:      %s\n", info.profile.c_str());
  std::printf("library:      %s\n", info.library.c_str());
  std::printf("indexed:      %s\n",
              info.has_summary ? "yes (summary read)" : "no (read by a linear scan)");
  std::printf("duration:     %" PRIu64 ".%09" PRIu64 " s\n",
              static_cast<std::uint64_t>(duration / 1000000000ULL),
              static_cast<std::uint64_t>(duration % 1000000000ULL));
  std::printf("start:        %s (%" PRIu64 " ns)\n", iso8601(info.start_time_ns).c_str(),
              info.start_time_ns);
  std::printf("end:          %s (%" PRIu64 " ns)\n", iso8601(info.end_time_ns).c_str(),
              info.end_time_ns);
  std::printf("messages:     %" PRIu64 "\n", info.message_count);
  std::string compressions;
  for (const auto& [name, count] : info.compression_chunks) {
    compressions +=
        (compressions.empty() ? "" : ", ") + compression_label(name) + ": " + std::to_string(count);
  }
  std::printf("chunks:       %" PRIu64 "%s%s%s\n", info.chunk_count,
              compressions.empty() ? "" : " (", compressions.c_str(),
              compressions.empty() ? "" : ")");
  std::printf("channels:     %zu\n", info.channels.size());
  for (const auto& ch : info.channels) {
    const auto* schema = find_schema(info, ch.schema_id);
    std::printf("  [%u] %s\n", static_cast<unsigned>(ch.id), ch.topic.c_str());
    std::printf("      schema:   %s (%s)\n", schema != nullptr ? schema->name.c_str() : "(none)",
                schema != nullptr ? schema->encoding.c_str() : "");
    std::printf("      encoding: %s\n", ch.message_encoding.c_str());
    std::printf("      messages: %" PRIu64 "\n", count_of(info, ch.id));
    for (const auto& [key, value] : ch.metadata) {
      std::string one_line = value;
      for (char& c : one_line) {
        if (c == '\n') c = ' ';
      }
      std::printf("      %s: %s\n", key.c_str(), one_line.c_str());
    }
  }
  std::printf("problems:     %zu\n", info.problems.size());
  for (const auto& p : info.problems) std::printf("  - %s\n", p.c_str());
}

nlohmann::json info_json(const std::string& path, const mwd::mcap::FileInfo& info) {
  nlohmann::json j;
  j["path"] = path;
  j["size_bytes"] = info.file_size;
  j["profile"] = info.profile;
  j["library"] = info.library;
  j["indexed"] = info.has_summary;
  j["start_time_ns"] = info.start_time_ns;
  j["end_time_ns"] = info.end_time_ns;
  j["start_time"] = iso8601(info.start_time_ns);
  j["end_time"] = iso8601(info.end_time_ns);
  j["duration_ns"] = info.end_time_ns - info.start_time_ns;
  j["message_count"] = info.message_count;
  j["chunk_count"] = info.chunk_count;
  nlohmann::json compression = nlohmann::json::object();
  for (const auto& [name, count] : info.compression_chunks)
    compression[compression_label(name)] = count;
  j["chunk_compression"] = compression;
  nlohmann::json channels = nlohmann::json::array();
  for (const auto& ch : info.channels) {
    const auto* schema = find_schema(info, ch.schema_id);
    nlohmann::json c;
    c["id"] = ch.id;
    c["topic"] = ch.topic;
    c["schema_name"] = schema != nullptr ? schema->name : "";
    c["schema_encoding"] = schema != nullptr ? schema->encoding : "";
    c["message_encoding"] = ch.message_encoding;
    c["message_count"] = count_of(info, ch.id);
    c["metadata"] = ch.metadata;
    channels.push_back(c);
  }
  j["channels"] = channels;
  j["problems"] = info.problems;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace mwd;
  service::CliApp cli_app{"mwd-mcap", kDescription, kNotes};
  CLI::App& app = cli_app.cli();
  const auto fail = [&cli_app](const core::Status& s) {
    return cli_app.fail(exit_code_for(s), s.message());
  };
  app.require_subcommand(1);

  std::string info_path;
  bool json = false, verify = false;
  auto* info_cmd = app.add_subcommand("info", "what an MCAP file holds");
  info_cmd->add_option("file", info_path, "the MCAP file")->required()->type_name("FILE");
  info_cmd->add_flag("--json", json, "print a JSON object instead of text");
  info_cmd->add_flag("--verify", verify,
                     "also decode every chunk and check its CRC (slower; lists damaged chunks)");

  std::string cat_path;
  std::vector<std::string> topics;
  auto* cat_cmd = app.add_subcommand("cat", "print one line per message");
  cat_cmd->add_option("file", cat_path, "the MCAP file")->required()->type_name("FILE");
  cat_cmd->add_option("--topic", topics, "only this topic (repeatable)")->type_name("T");

  std::string in_path, out_path, compression_text = "zstd";
  auto* recover_cmd = app.add_subcommand("recover", "rewrite a damaged file as a valid one");
  recover_cmd->add_option("in", in_path, "the damaged MCAP file")->required()->type_name("IN");
  recover_cmd->add_option("out", out_path, "the file to write")->required()->type_name("OUT");
  recover_cmd->add_option("--compression", compression_text, "zstd (default), lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));

  if (auto code = cli_app.parse(argc, argv)) return *code;

  if (info_cmd->parsed()) {
    auto reader = mcap::Reader::open(info_path);
    if (!reader.ok()) return fail(reader.status());
    if (verify) {
      core::Status s = reader.value().read_messages(
          {},
          [](const mcap::MessageView&, const mcap::Channel&, const mcap::Schema*) { return true; });
      if (!s.ok()) return fail(s);
    }
    const mcap::FileInfo& info = reader->info();
    if (json) {
      std::cout << info_json(info_path, info).dump(2) << "\n";
    } else {
      print_info_text(info_path, info);
    }
    return 0;
  }

  if (cat_cmd->parsed()) {
    auto reader = mcap::Reader::open(cat_path);
    if (!reader.ok()) return fail(reader.status());
    mcap::ReadOptions options;
    options.topics = std::set<std::string>(topics.begin(), topics.end());
    core::Status s = reader.value().read_messages(
        options, [](const mcap::MessageView& m, const mcap::Channel& ch, const mcap::Schema*) {
          char hex[2 * 16 + 1] = {0};
          const std::size_t n = m.size < 16 ? m.size : 16;
          for (std::size_t i = 0; i < n; ++i) std::snprintf(hex + 2 * i, 3, "%02x", m.data[i]);
          std::printf("%" PRIu64 " %s %" PRIu32 " %zu %s\n", m.log_time_ns, ch.topic.c_str(),
                      m.sequence, m.size, hex);
          return true;
        });
    if (!s.ok()) return fail(s);
    for (const auto& p : reader->problems())
      std::fprintf(stderr, "mwd-mcap: problem: %s\n", p.c_str());
    return 0;
  }

  // recover
  auto compression = mcap::parse_compression(compression_text);
  if (!compression.ok()) return fail(compression.status());
  mcap::WriterOptions options;
  options.compression = *compression;
  auto report = mcap::recover(in_path, out_path, options);
  if (!report.ok()) return fail(report.status());
  std::printf(
      "recovered %" PRIu64 " messages from %" PRIu64 " chunks into %s; %" PRIu64 " chunks lost\n",
      report->messages_recovered, report->chunks_recovered, out_path.c_str(), report->chunks_lost);
  std::printf("problems: %zu\n", report->problems.size());
  for (const auto& p : report->problems) std::printf("  - %s\n", p.c_str());
  return 0;
}
