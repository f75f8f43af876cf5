// GET / (the inspector page), its script and style, and GET /openapi.yaml:
// files built into the binary. The page calls the API from the browser with
// the key the user types in; the files themselves carry no data.
#include "routes.h"

namespace graft::server {
namespace {

std::string content_type(std::string_view file_name) {
  auto ends_with = [file_name](std::string_view suffix) {
    return file_name.size() >= suffix.size() && file_name.substr(file_name.size() - suffix.size()) == suffix;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".yaml")) return "application/yaml";
  return "application/octet-stream";
}

}  // namespace

OperationHandler handlers::embedded_file(const EmbeddedAsset& asset) {
  return [&asset, type = content_type(asset.file_name)](const OperationCall&) {
    OperationReply reply = OperationReply::content(std::string(asset.bytes), type);
    // Same-origin only: the page loads nothing from elsewhere, and frames
    // and BEVs arrive as data: and blob: URLs.
    reply.headers = {{"Content-Security-Policy", "default-src 'self'; img-src 'self' data: blob:; frame-ancestors 'none'"},
                     {"X-Content-Type-Options", "nosniff"},
                     {"Cache-Control", "no-cache"}};
    return reply;
  };
}

}  // namespace graft::server
