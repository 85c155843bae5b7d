// SPDX-License-Identifier: MIT
// The page's files (host/serve/web/), embedded in the binary by
// web/embed.cmake: each with the URL path it is served at and its type.
#ifndef VRC_HOST_SERVE_ASSETS_H_
#define VRC_HOST_SERVE_ASSETS_H_

#include <cstddef>
#include <string_view>
#include <vector>

namespace vrc::host::serve {

struct WebAsset {
  const char* path;  // "/app.js"; "/index.html" is also served at "/"
  const char* type;  // the Content-Type
  const char* data;
  size_t size;
};

// Every embedded file, in host/serve/CMakeLists.txt's order.
const std::vector<WebAsset>& WebAssets();
// The file served at `path` ("/" is "/index.html"); null for none.
const WebAsset* FindWebAsset(std::string_view path);

}  // namespace vrc::host::serve

#endif  // VRC_HOST_SERVE_ASSETS_H_
