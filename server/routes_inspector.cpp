// GET / (the inspector page), its script and style, and GET /openapi.yaml:
// files built into the binary. The page calls the API from the browser with
// the key the user types in; the files themselves carry no data.
#include <cctype>

#include "routes.h"

namespace graft::server {

std::string embedded_media_type(std::string_view file_name) {
  auto ends_with = [file_name](std::string_view suffix) {
    return file_name.size() >= suffix.size() && file_name.substr(file_name.size() - suffix.size()) == suffix;
  };
  if (ends_with(".html")) return "text/html; charset=utf-8";
  if (ends_with(".js")) return "text/javascript; charset=utf-8";
  if (ends_with(".css")) return "text/css; charset=utf-8";
  if (ends_with(".yaml")) return "application/yaml";
  return "application/octet-stream";
}

namespace {

// The API description states the limits this server's config sets: the
// answer request's k is at most answer.max_k. The document holds the default
// config's value on that one line; a document without exactly one such line
// stops the server at start, rather than describe a limit it does not know.
std::string with_config_limits(std::string_view document, const Config& config) {
  constexpr std::string_view kBefore = "k: {type: integer, minimum: 1, maximum: ";
  constexpr std::string_view kAfter = ", description: Egocentric frame budget";
  std::string out(document);
  std::size_t found = std::string::npos, count = 0, digits_end = 0;
  for (std::size_t at = out.find(kBefore); at != std::string::npos; at = out.find(kBefore, at + 1)) {
    std::size_t end = at + kBefore.size();
    while (end < out.size() && std::isdigit(static_cast<unsigned char>(out[end]))) ++end;
    if (out.compare(end, kAfter.size(), kAfter) != 0) continue;
    found = at + kBefore.size();
    digits_end = end;
    ++count;
  }
  if (count != 1)
    throw Error(ErrorKind::Internal, "openapi.yaml: expected one answer request 'k' with a maximum, found " +
                                         std::to_string(count));
  return out.replace(found, digits_end - found, std::to_string(config.answer.max_k));
}

}  // namespace

OperationHandler handlers::embedded_file(const EmbeddedAsset& asset, const Config& config) {
  const bool api_description = asset.url == "/openapi.yaml";
  return [bytes = api_description ? with_config_limits(asset.bytes, config) : std::string(asset.bytes),
          type = embedded_media_type(asset.file_name)](const OperationCall&) {
    OperationReply reply = OperationReply::content(bytes, type);
    // Same-origin only: the page loads nothing from elsewhere, and frames
    // and BEVs arrive as data: and blob: URLs.
    reply.headers = {{"Content-Security-Policy", "default-src 'self'; img-src 'self' data: blob:; frame-ancestors 'none'"},
                     {"X-Content-Type-Options", "nosniff"},
                     {"Cache-Control", "no-cache"}};
    return reply;
  };
}

}  // namespace graft::server
