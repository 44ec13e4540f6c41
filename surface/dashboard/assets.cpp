#include "assets.hpp"

namespace mwd::dashboard {

const Asset* find_asset(std::string_view url_path) {
  url_path = url_path.substr(0, url_path.find('?'));
  if (url_path == "/") url_path = "/index.html";
  for (const Asset& asset : embedded_assets()) {
    if (asset.path == url_path) return &asset;
  }
  return nullptr;
}

}  // namespace mwd::dashboard
