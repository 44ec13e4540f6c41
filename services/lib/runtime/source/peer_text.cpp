#include "mwd/runtime/peer_text.hpp"

#include <algorithm>

namespace mwd::runtime {
namespace {

bool is_printable_ascii(unsigned char c) {
  return c >= 0x20 && c <= 0x7E;
}

}  // namespace

std::string escape_for_log(std::string_view text) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\\':
        out += "\\\\";
        break;
      default:
        if (is_printable_ascii(c)) {
          out += ch;
        } else {
          out += "\\x";
          out += kHex[c >> 4];
          out += kHex[c & 0x0F];
        }
    }
  }
  return out;
}

core::Status check_tool_id(std::string_view tool_id) {
  if (tool_id.empty()) return {core::StatusCode::kInvalidArgument, "empty tool id"};
  // Quote at most a little more than the limit: the id itself is the peer's.
  const std::string quoted = escape_for_log(tool_id.substr(0, kMaxToolIdLength + 8));
  if (tool_id.size() > kMaxToolIdLength) {
    return {core::StatusCode::kInvalidArgument,
            "tool id of " + std::to_string(tool_id.size()) + " bytes (at most " +
                std::to_string(kMaxToolIdLength) + "): '" + quoted + "...'"};
  }
  if (!std::all_of(tool_id.begin(), tool_id.end(),
                   [](char c) { return is_printable_ascii(static_cast<unsigned char>(c)); })) {
    return {core::StatusCode::kInvalidArgument,
            "tool id with a byte that is not printable ASCII: '" + quoted + "'"};
  }
  return {};
}

}  // namespace mwd::runtime
