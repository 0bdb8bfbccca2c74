#include "asset.hpp"

namespace arm::view {

const Asset* findAsset(std::span<const Asset> assets, std::string_view path) {
  for (const Asset& asset : assets) {
    if (asset.path == path) return &asset;
  }
  return nullptr;
}

}  // namespace arm::view
