// Cross-origin requests from browsers (server.cors_allowed_origins). Off when
// the list is empty: no CORS header is ever sent, so browsers keep pages of
// other origins from reading any reply. For a listed origin (exact
// "scheme://host[:port]", no wildcard) a reply carries
// Access-Control-Allow-Origin with that origin and exposes X-Request-Id and
// Retry-After; a preflight (OPTIONS with Access-Control-Request-Method) is
// answered with the path's methods, the request headers a client needs
// (Authorization, Content-Type, X-Request-Id) and a max age. Origins not listed
// get no CORS header at all. Model-spending POSTs cannot be sent as a "simple"
// cross-origin request anyway: a body must be application/json (415 otherwise),
// which needs a preflight.
#pragma once

#include "http.h"

#include <string>
#include <vector>

namespace graft::server {

// "scheme://host[:port]" (http or https) with nothing after it: what a browser
// sends as Origin. The config reader refuses other entries.
bool is_cors_origin(const std::string& origin);

class CorsPolicy {
 public:
  // `origins`: each is_cors_origin.
  explicit CorsPolicy(std::vector<std::string> origins) : origins_(std::move(origins)) {}

  bool enabled() const { return !origins_.empty(); }

  // Headers for any reply to `request` (errors included).
  void add_headers(const httplib::Request& request, httplib::Response& response) const;
  // The preflight headers of an OPTIONS reply on a path serving `methods`
  // ("GET, OPTIONS"), when the request is a preflight from a listed origin.
  void add_preflight_headers(const httplib::Request& request, const std::string& methods,
                             httplib::Response& response) const;

 private:
  const std::string* listed_origin(const httplib::Request& request) const;
  std::vector<std::string> origins_;
};

}  // namespace graft::server
