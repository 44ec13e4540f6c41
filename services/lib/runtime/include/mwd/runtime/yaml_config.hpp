#pragma once
// Reading YAML config files at the edge: typed look-ups that name the key and file in their
// errors, so a bad config stops a service with a message a person can act on.

#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mwd/core/status.hpp"

namespace mwd::runtime {

// Parses a file; kIoError when it cannot be read, kParseError (with line) when it is not YAML.
core::Result<YAML::Node> load_yaml_file(const std::string& path);
core::Result<YAML::Node> parse_yaml_text(const std::string& text, const std::string& origin);

// Reads node[key] into value when present (value keeps its default otherwise). Fails with
// kInvalidArgument naming `where.key` when the value has the wrong type.
template <typename T>
core::Status read_optional(const YAML::Node& node, const std::string& key, T& value,
                           const std::string& where) {
  const YAML::Node child = node[key];
  if (!child) return {};
  try {
    value = child.as<T>();
  } catch (const YAML::Exception& e) {
    return core::Status{
        core::StatusCode::kInvalidArgument,
        where + "." + key + ": " + e.msg + " (line " + std::to_string(child.Mark().line + 1) + ")"};
  }
  return {};
}

// The directory of a config file's path ("." for a bare name): relative paths inside a config
// are taken from there.
std::string directory_of(const std::string& path);

// Fails naming every key of `node` that is not in `known` (a typo must not pass in silence).
core::Status reject_unknown_keys(const YAML::Node& node, const std::vector<std::string>& known,
                                 const std::string& where);

}  // namespace mwd::runtime
