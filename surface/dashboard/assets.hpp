#pragma once
// The page's files, built into the binary (embed_assets.cmake): a rig has no internet, so
// nothing is fetched at run time. Nothing here fails; find_asset returns null for an unknown path.

#include <string_view>
#include <vector>

namespace mwd::dashboard {

struct Asset {
  std::string_view path;          // URL path, e.g. "/index.html"
  std::string_view content_type;  // e.g. "text/html; charset=utf-8"
  std::string_view body;
};

const std::vector<Asset>& embedded_assets();

// "/" is "/index.html"; a query string is ignored.
const Asset* find_asset(std::string_view url_path);

}  // namespace mwd::dashboard
