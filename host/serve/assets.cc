// SPDX-License-Identifier: MIT
#include "host/serve/assets.h"

#include <iterator>

#include "host/serve/web_assets.h"

namespace vrc::host::serve {

const std::vector<WebAsset>& WebAssets() {
  static const std::vector<WebAsset> assets(std::begin(kWebAssets),
                                            std::end(kWebAssets));
  return assets;
}

const WebAsset* FindWebAsset(std::string_view path) {
  if (path == "/") path = "/index.html";
  for (const WebAsset& a : WebAssets()) {
    if (path == a.path) return &a;
  }
  return nullptr;
}

}  // namespace vrc::host::serve
