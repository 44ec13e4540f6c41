#include "mwd/mcap/mcap_recover.hpp"

#include <filesystem>
#include <map>
#include <system_error>

#include "mwd/mcap/mcap_reader.hpp"

namespace mwd::mcap {

using core::Result;
using core::Status;
using core::StatusCode;

namespace {

// The writer's options: the input's profile unless the caller names one.
WriterOptions output_options(const Reader& reader, const WriterOptions& options) {
  WriterOptions out_options = options;
  if (out_options.profile.empty()) out_options.profile = reader.info().profile;
  return out_options;
}

// Every message the reader can read, with its schemas and channels, into the writer (closed).
Result<RecoverReport> copy_readable(Reader& reader, Writer& writer) {
  const FileInfo& info = reader.info();
  RecoverReport report;
  // Ids are renumbered densely by the writer; map the input's ids onto them.
  std::map<std::uint16_t, std::uint16_t> schema_ids;
  for (const Schema& schema : info.schemas) {
    Result<std::uint16_t> id = writer.add_schema(schema.name, schema.encoding, schema.data);
    if (!id.ok()) return id.status();
    schema_ids[schema.id] = *id;
  }
  std::map<std::uint16_t, std::uint16_t> channel_ids;
  for (const Channel& channel : info.channels) {
    std::uint16_t schema_id = 0;
    if (channel.schema_id != 0) {
      auto it = schema_ids.find(channel.schema_id);
      if (it == schema_ids.end()) {
        report.problems.push_back("channel " + std::to_string(channel.id) + " ('" + channel.topic +
                                  "') refers to missing schema " +
                                  std::to_string(channel.schema_id) + "; written without schema");
      } else {
        schema_id = it->second;
      }
    }
    Result<std::uint16_t> id =
        writer.add_channel(schema_id, channel.topic, channel.message_encoding, channel.metadata);
    if (!id.ok()) return id.status();
    channel_ids[channel.id] = *id;
  }

  Status write_status;
  Status s =
      reader.read_messages({}, [&](const MessageView& m, const Channel& channel, const Schema*) {
        auto it = channel_ids.find(channel.id);
        if (it == channel_ids.end()) {
          // Learnt inside a chunk during the read: add it now.
          std::uint16_t schema_id = 0;
          auto sit = schema_ids.find(channel.schema_id);
          if (sit != schema_ids.end()) schema_id = sit->second;
          Result<std::uint16_t> id = writer.add_channel(schema_id, channel.topic,
                                                        channel.message_encoding, channel.metadata);
          if (!id.ok()) {
            write_status = id.status();
            return false;
          }
          it = channel_ids.emplace(channel.id, *id).first;
        }
        MessageView out = m;
        out.channel_id = it->second;
        write_status = writer.write(out);
        if (!write_status.ok()) return false;
        ++report.messages_recovered;
        return true;
      });
  if (!s.ok()) return s;
  if (!write_status.ok()) return write_status;
  s = writer.close();
  if (!s.ok()) return s;

  report.chunks_recovered = reader.chunks_read();
  report.chunks_lost = reader.chunks_skipped() + reader.incomplete_chunks();
  report.problems.insert(report.problems.begin(), reader.problems().begin(),
                         reader.problems().end());
  return report;
}

}  // namespace

Result<RecoverReport> recover(const std::string& in_path, const std::string& out_path,
                              const WriterOptions& options) {
  std::error_code ec;
  if (std::filesystem::exists(out_path, ec) && std::filesystem::equivalent(in_path, out_path, ec)) {
    return Status(StatusCode::kInvalidArgument,
                  "recover would overwrite its input " + in_path + "; choose another output");
  }
  Result<Reader> opened = Reader::open(in_path);
  if (!opened.ok()) return opened.status();
  Result<Writer> created = Writer::open(out_path, output_options(opened.value(), options));
  if (!created.ok()) return created.status();
  return copy_readable(opened.value(), created.value());
}

Result<RecoverReport> recover_memory(const std::uint8_t* data, std::size_t size,
                                     std::vector<std::uint8_t>& out, const WriterOptions& options) {
  Result<Reader> opened = Reader::open_memory(data, size);
  if (!opened.ok()) return opened.status();
  Result<Writer> created = Writer::open_memory(out, output_options(opened.value(), options));
  if (!created.ok()) return created.status();
  return copy_readable(opened.value(), created.value());
}

}  // namespace mwd::mcap
