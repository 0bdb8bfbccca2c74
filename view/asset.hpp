#pragma once
// The page's files as arm-view serves them: each at its path, with its content type. Modules must come as
// text/javascript, or a browser refuses to run them (the server sends nosniff). Free of Boost, for the unit tests.
#include <span>
#include <string_view>

namespace arm::view {

// A file compiled into the binary (view/assets, embedded by cmake/EmbedAssets.cmake).
struct Asset {
  std::string_view path;  // "/", "/main.js"
  std::string_view content_type;
  std::string_view body;
};

// The asset served at path exactly (no query), or null: anything not compiled in is a 404.
const Asset* findAsset(std::span<const Asset> assets, std::string_view path);

}  // namespace arm::view
