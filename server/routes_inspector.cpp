// GET / (the inspector page), its script and style, and GET /openapi.yaml:
// files built into the binary. The page calls the API from the browser with
// the key the user types in; the files themselves carry no data.
#include <algorithm>
#include <cctype>

#include "routes.h"
#include "wire/wire.h"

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

// A limit the API description states from this server's code or config: the
// one line of the document holding `locator` holds one "maximum: N", and N
// becomes `maximum`.
struct StatedLimit {
  std::string_view locator;
  long long maximum;
};

// The API description states the limits this server enforces: the answer
// request's k (answer.max_k), the BEV canvas sides (bev.max_width,
// bev.max_height) and the frame page size. The document holds the default
// config's values; one whose lines do not locate each limit exactly once
// stops the server at start, rather than describe a limit it does not know.
std::string with_stated_limits(std::string_view document, const Config& config) {
  const StatedLimit limits[] = {{"description: Egocentric frame budget", config.answer.max_k},
                                {"BevCanvasWidth: {", config.bev.limits.max_width},
                                {"BevCanvasHeight: {", config.bev.limits.max_height},
                                {"FramePageLimit: {", wire::kMaxFramesPage}};
  std::string out(document);
  for (const StatedLimit& limit : limits) {
    constexpr std::string_view kMaximum = "maximum: ";
    std::size_t digits = std::string::npos, digits_end = 0, count = 0;
    for (std::size_t at = out.find(limit.locator); at != std::string::npos; at = out.find(limit.locator, at + 1)) {
      const std::size_t line = out.rfind('\n', at) + 1;  // npos + 1 == 0 on the first line
      const std::size_t line_end = std::min(out.find('\n', at), out.size());
      const std::size_t found = out.find(kMaximum, line);
      if (found == std::string::npos || found >= line_end || out.find(kMaximum, found + 1) < line_end) continue;
      digits = found + kMaximum.size();
      digits_end = digits;
      while (digits_end < line_end && std::isdigit(static_cast<unsigned char>(out[digits_end]))) ++digits_end;
      if (digits_end > digits) ++count;
    }
    if (count != 1)
      throw Error(ErrorKind::Internal, "openapi.yaml: expected one line with '" + std::string(limit.locator) +
                                           "' and a maximum, found " + std::to_string(count));
    out.replace(digits, digits_end - digits, std::to_string(limit.maximum));
  }
  return out;
}

}  // namespace

OperationHandler handlers::embedded_file(const EmbeddedAsset& asset, const Config& config) {
  const bool api_description = asset.url == "/openapi.yaml";
  return [bytes = api_description ? with_stated_limits(asset.bytes, config) : std::string(asset.bytes),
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
