#pragma once
// A WITS level 0 reader for tests, written from the format's definition (not the project's
// encoder): "&&", lines of a 4-digit item id followed by the value, "!!"; CR LF or LF. Returns
// the complete records of a byte stream (item id -> value text); a record cut off at the end is
// not returned.

#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace mwd::test {

using WitsRecord = std::map<std::string, std::string>;

inline std::vector<WitsRecord> decode_wits(const std::string& stream) {
  static const std::regex kItem(R"(^(\d{4})(.*)$)");
  std::vector<WitsRecord> records;
  std::optional<WitsRecord> open;
  std::istringstream in(stream);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    if (line == "&&") {
      open.emplace();
    } else if (line == "!!" && open) {
      records.push_back(*open);
      open.reset();
    } else if (open && std::regex_match(line, m, kItem)) {
      (*open)[m[1].str()] = m[2].str();
    }
  }
  return records;
}

}  // namespace mwd::test
