#include "mwd/mcap/mcap_reader.hpp"

#include <cstring>

#include "reader_impl.hpp"

namespace mwd::mcap {

using core::Result;
using core::Status;
using core::StatusCode;
using detail::Cursor;

void Reader::Impl::learn_schema(Schema schema) {
  if (schema.id == 0) return;  // invalid by the spec; ignored
  const bool inserted = schemas.emplace(schema.id, schema).second;
  if (inserted && !info_frozen) info.schemas.push_back(std::move(schema));
}

void Reader::Impl::learn_channel(Channel channel) {
  auto [it, inserted] = channels.emplace(channel.id, channel);
  if (!inserted) return;
  channel_by_id[channel.id] = &it->second;
  if (!info_frozen) info.channels.push_back(std::move(channel));
}

bool Reader::Impl::parse_schema(const std::uint8_t* p, std::uint64_t n, Schema& s) {
  Cursor c(p, n);
  s.id = c.u16();
  s.name = c.string();
  s.encoding = c.string();
  s.data = c.string();
  return c.ok();
}

bool Reader::Impl::parse_channel(const std::uint8_t* p, std::uint64_t n, Channel& ch) {
  Cursor c(p, n);
  ch.id = c.u16();
  ch.schema_id = c.u16();
  ch.topic = c.string();
  ch.message_encoding = c.string();
  ch.metadata = c.string_map();
  return c.ok();
}

Status Reader::Impl::load(std::uint64_t size) {
  const std::uint8_t* base = file.data();
  if (size < detail::kMagicSize || std::memcmp(base, detail::kMagic, detail::kMagicSize) != 0) {
    return Status(StatusCode::kInvalidArgument,
                  path + " is not an MCAP file (" +
                      (size < detail::kMagicSize ? std::to_string(size) + " bytes, no magic"
                                                 : std::string("bad magic")) +
                      ")");
  }
  info.file_size = size;
  parse_header();
  info.has_summary = read_summary();
  if (!info.has_summary) linear_scan();
  info_frozen = true;
  return {};
}

Reader::Reader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Reader::Reader(Reader&& other) noexcept = default;
Reader& Reader::operator=(Reader&& other) noexcept = default;
Reader::~Reader() = default;

Result<Reader> Reader::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  Status s = impl->file.map(path);
  if (!s.ok()) return s;
  s = impl->load(impl->file.size());
  if (!s.ok()) return s;
  return Reader(std::move(impl));
}

Result<Reader> Reader::open_memory(const std::uint8_t* data, std::size_t size) {
  auto impl = std::make_unique<Impl>();
  impl->path = "the buffer";
  impl->file.view(data, size);
  Status s = impl->load(size);
  if (!s.ok()) return s;
  return Reader(std::move(impl));
}

const FileInfo& Reader::info() const {
  return impl_->info;
}
const std::vector<std::string>& Reader::problems() const {
  return impl_->info.problems;
}
std::uint64_t Reader::chunks_read() const {
  return impl_->chunks_read;
}
std::uint64_t Reader::chunks_skipped() const {
  return impl_->chunks_skipped;
}
std::uint64_t Reader::incomplete_chunks() const {
  return impl_->incomplete_chunks;
}

core::Status Reader::read_messages(
    const ReadOptions& options,
    const std::function<bool(const MessageView&, const Channel&, const Schema*)>& visit) {
  if (!visit) return {StatusCode::kInvalidArgument, "read_messages needs a visit function"};
  return impl_->read(options, visit);
}

}  // namespace mwd::mcap
