#pragma once
// The page's files, compiled in from view/assets by cmake/EmbedAssets.cmake.
#include <span>

#include "asset.hpp"

namespace arm::view {

std::span<const Asset> embeddedAssets();

}  // namespace arm::view
