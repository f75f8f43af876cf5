// Files built into the binary (server/embed_assets.cmake): the inspector page
// and openapi/openapi.yaml, served as they were at build time.
#pragma once

#include <string_view>
#include <vector>

namespace graft::server {

struct EmbeddedAsset {
  std::string_view url;           // where it is served, e.g. "/inspector/inspector.js"
  std::string_view file_name;     // the embedded file's name, e.g. "inspector.js"
  std::string_view bytes;
};

const std::vector<EmbeddedAsset>& embedded_assets();

}  // namespace graft::server
