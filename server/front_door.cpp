#include "front_door.h"

#include <algorithm>
#include <chrono>

#include "embedded_assets.h"
#include "error_mapping.h"
#include "request_id.h"

namespace graft::server {

namespace {

const std::string kNoHost;

int pattern_index(const Router& router, const std::string& pattern) {
  const auto& patterns = router.patterns();
  const auto it = std::find(patterns.begin(), patterns.end(), pattern);
  return it == patterns.end() ? -1 : static_cast<int>(it - patterns.begin());
}

}  // namespace

FrontDoor::FrontDoor(const HttpSettings& settings, ApiKeys keys, const Router& router, ServerMetrics& metrics)
    : keys_(std::move(keys)),
      hosts_(settings.allowed_hosts, is_loopback_address(settings.host)),
      cors_(settings.cors_allowed_origins),
      router_(router),
      metrics_(metrics),
      health_pattern_(pattern_index(router, "/health")),
      ready_pattern_(pattern_index(router, "/ready")) {
  for (const EmbeddedAsset& asset : embedded_assets()) keyless_patterns_.push_back(pattern_index(router, std::string(asset.url)));
}

void FrontDoor::admit(const httplib::Request& request, const Router::Match& match) const {
  if (match.pattern >= 0 && (match.pattern == health_pattern_ || match.pattern == ready_pattern_)) return;
  if (!hosts_.allows_any()) {
    const auto found = request.headers.find("Host");
    const std::string& host = found == request.headers.end() ? kNoHost : found->second;
    if (!hosts_.allows(host))
      throw Error(ErrorKind::InvalidRequest,
                  "Host '" + host + "' is not one this server answers to (server.allowed_hosts: " +
                      hosts_.describe() + ")",
                  {{"host", host}});
  }
  if (keys_.empty() || request.method == "OPTIONS") return;
  if (std::find(keyless_patterns_.begin(), keyless_patterns_.end(), match.pattern) != keyless_patterns_.end()) return;
  const std::size_t headers = request.get_header_value_count("Authorization");
  if (headers == 0)
    throw Error(ErrorKind::Authentication, "an API key is required: send Authorization: Bearer <key>");
  const std::string authorization = request.get_header_value("Authorization");  // the token views it
  const auto token = headers == 1 ? bearer_token(authorization) : std::nullopt;
  if (!token)
    throw Error(ErrorKind::Authentication, "the Authorization header is not one 'Bearer <key>'");
  if (!keys_.accepts(*token)) throw Error(ErrorKind::Authentication, "the API key is not valid");
}

void FrontDoor::serve(httplib::Request& request, httplib::Response& response, std::exception_ptr refusal) const {
  const auto started = std::chrono::steady_clock::now();
  const std::string& id = request_id::assign(request);  // routes read it from the request
  const Router::Match match = router_.match(request.method, request.path);
  try {
    if (refusal) std::rethrow_exception(refusal);
    admit(request, match);
    if (request.method == "OPTIONS" && match.pattern >= 0) {
      const std::string allow = router_.allow(request.path);
      response.status = 204;
      response.set_header("Allow", allow);
      cors_.add_preflight_headers(request, allow, response);
    } else {
      router_.dispatch(match, request, response);
    }
  } catch (...) {
    send_exception(response, std::current_exception());
  }
  if (response.status == -1) response.status = 200;  // a handler that set content only
  // Visible ASCII by construction: no need for set_header's line-break scan.
  response.headers.emplace(request_id::kHeader, id);
  cors_.add_headers(request, response);
  metrics_.record_request(match.pattern, response.status,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

std::string check_exposure(const HttpSettings& settings, const ApiKeys& keys) {
  if (!keys.empty())
    return std::to_string(keys.size()) + " inbound API key(s) loaded; every route but /health and /ready needs one";
  std::string sources = settings.api_keys_env.empty() ? std::string("server.api_keys_env is empty")
                                                      : "server.api_keys_env names " + settings.api_keys_env +
                                                            ", which is unset or empty";
  sources += settings.api_keys_file.empty() ? ", server.api_keys_file is empty" : ", server.api_keys_file holds none";
  if (is_loopback_address(settings.host))
    return "no inbound API keys (" + sources + "): serving without authentication on loopback " + settings.host;
  if (settings.allow_unauthenticated)
    return "WARNING: no inbound API keys and server.allow_unauthenticated is true: anyone who reaches " +
           settings.host + " can spend model time";
  throw Error(ErrorKind::InvalidRequest,
              "refusing to serve on " + settings.host + ", which is not a loopback address, without inbound API keys (" +
                  sources + "); give keys (server.api_keys_env or server.api_keys_file), or set "
                  "server.allow_unauthenticated: true when something in front authenticates");
}

}  // namespace graft::server
