#include "mwd/mcap/mcap_types.hpp"

namespace mwd::mcap {

const char* compression_name(Compression c) {
  switch (c) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

core::Result<Compression> parse_compression(const std::string& s) {
  if (s == "none" || s.empty()) return Compression::kNone;
  if (s == "zstd") return Compression::kZstd;
  if (s == "lz4") return Compression::kLz4;
  return core::Status{core::StatusCode::kInvalidArgument,
                      "unknown compression '" + s + "' (expected none, zstd or lz4)"};
}

}  // namespace mwd::mcap
