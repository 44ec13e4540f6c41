#include "mwd/runtime/yaml_config.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace mwd::runtime {

core::Result<YAML::Node> parse_yaml_text(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return core::Status{core::StatusCode::kParseError,
                        origin + ": line " + std::to_string(e.mark.line + 1) + ": " + e.msg};
  }
}

core::Result<YAML::Node> load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    return core::Status{core::StatusCode::kIoError, "cannot read config file " + path};
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_yaml_text(text.str(), path);
}

core::Status reject_unknown_keys(const YAML::Node& node, const std::vector<std::string>& known,
                                 const std::string& where) {
  if (!node || !node.IsMap()) return {};
  std::string unknown;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      unknown += (unknown.empty() ? "" : ", ") + key;
    }
  }
  if (unknown.empty()) return {};
  return core::Status{core::StatusCode::kInvalidArgument, where + ": unknown key(s): " + unknown};
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace mwd::runtime
