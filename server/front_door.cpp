#include "front_door.h"

#include <algorithm>
#include <chrono>

#include "error_mapping.h"
#include "request_id.h"

namespace graft::server {

namespace {

const std::string kNoHost;

// The one Bearer token of the request; 401 naming `what` is needed otherwise.
std::string_view presented_key(const httplib::Request& request, const std::string& what) {
  const std::size_t headers = request.get_header_value_count("Authorization");
  if (headers == 0)
    throw Error(ErrorKind::Unauthenticated, what + " is required: send Authorization: Bearer <key>");
  const auto found = request.headers.find("Authorization");
  const auto token = headers == 1 ? bearer_token(found->second) : std::nullopt;
  if (!token)
    throw Error(ErrorKind::Unauthenticated, "the Authorization header is not one 'Bearer <key>'");
  return *token;
}

int pattern_index(const Router& router, const std::string& pattern) {
  const auto& patterns = router.patterns();
  const auto it = std::find(patterns.begin(), patterns.end(), pattern);
  return it == patterns.end() ? -1 : static_cast<int>(it - patterns.begin());
}

}  // namespace

FrontDoor::FrontDoor(const FrontDoorSettings& settings, const ConnectionSettings& connection, ApiKeys keys,
                     ApiKeys admin_keys, const Router& router, ServerMetrics& metrics)
    : settings_(settings),
      server_body_{connection.intake.body_limit_bytes, "server.body_limit_bytes", connection.intake.read_timeout_s,
                   false},
      keys_(std::move(keys)),
      admin_keys_(std::move(admin_keys)),
      hosts_(settings.allowed_hosts, is_loopback_address(connection.host)),
      cors_(settings.cors_allowed_origins),
      router_(router),
      metrics_(metrics),
      ready_pattern_(pattern_index(router, "/ready")) {}

void FrontDoor::admit(const httplib::Request& request, const Router::Match& match) const {
  if (!router_.checks_host(match)) return;
  if (!hosts_.allows_any()) {
    const auto found = request.headers.find("Host");
    const std::string& host = found == request.headers.end() ? kNoHost : found->second;
    if (!hosts_.allows(host))
      throw Error(ErrorKind::BadArgument,
                  "Host '" + host + "' is not one this server answers to (server.allowed_hosts: " +
                      hosts_.describe() + ")",
                  {{"host", host}});
  }
  if (router_.is_admin(match)) return admit_admin(request);
  if (keys_.empty() || request.method == "OPTIONS") return;
  if (router_.is_open(match)) return;
  if (!keys_.accepts(presented_key(request, "an API key")))
    throw Error(ErrorKind::Unauthenticated, "the API key is not valid");
}

void FrontDoor::admit_admin(const httplib::Request& request) const {
  if (admin_keys_.empty()) {
    throw Error(ErrorKind::NotPermitted,
                "scene writes are disabled: no admin keys are configured (server.admin_keys_env" +
                    (settings_.admin_keys_env.empty() ? std::string() : ", " + settings_.admin_keys_env) +
                    ", or server.admin_keys_file)");
  }
  if (!admin_keys_.accepts(presented_key(request, "an admin key")))
    throw Error(ErrorKind::Unauthenticated, "the admin key is not valid");
}

namespace {

// Whether the head says a body, or a coding of one, follows: the intake's
// checks of those (media type, coding, length) then wait for the key check.
bool announces_body(const httplib::Request& head) {
  return head.has_header("Transfer-Encoding") || head.has_header("Content-Encoding") ||
         head.has_header("Content-Type") ||
         (head.has_header("Content-Length") && head.get_header_value("Content-Length") != "0");
}

}  // namespace

BodyRules FrontDoor::body_rules(const httplib::Request& head) const {
  // Reads without a body skip the match (serve admits them).
  const bool writes = head.method != "GET" && head.method != "HEAD" && head.method != "OPTIONS";
  if (writes || announces_body(head)) {
    const Router::Match match = router_.match(head.method, head.path);
    // Who asks is settled before what the body may be: a client without a
    // valid key learns none of the limits (401 before 413 or 415).
    admit(head, match);
    if (router_.is_admin(match)) {
      return BodyRules{settings_.admin_body_limit_bytes, "server.admin_body_limit_bytes",
                       settings_.admin_read_timeout_s, router_.accepts_archive(match)};
    }
  }
  return server_body_;
}

void FrontDoor::serve(httplib::Request& request, httplib::Response& response, std::exception_ptr refusal) const {
  const auto started = std::chrono::steady_clock::now();
  const std::string& id = request_id::assign(request);  // routes read it from the request
  const Router::Match match = router_.match(request.method, request.path);
  try {
    if (refusal) std::rethrow_exception(refusal);
    if (draining_ && match.pattern >= 0 && match.pattern == ready_pattern_)
      throw Error(ErrorKind::Unavailable, "the server is shutting down: it finishes the requests it has");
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
    send_exception(response, std::current_exception(), id);
  }
  if (response.status == -1) response.status = 200;  // a handler that set content only
  // Visible ASCII by construction: no need for set_header's line-break scan.
  response.headers.emplace(request_id::kHeader, id);
  cors_.add_headers(request, response);
  metrics_.record_request(match.pattern, response.status,
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
}

std::string check_exposure(const FrontDoorSettings& settings, const std::string& host, const ApiKeys& keys) {
  if (!keys.empty())
    return std::to_string(keys.size()) + " inbound API key(s) loaded; every route but /health and /ready needs one";
  std::string sources = settings.api_keys_env.empty() ? std::string("server.api_keys_env is empty")
                                                      : "server.api_keys_env names " + settings.api_keys_env +
                                                            ", which is unset or empty";
  sources += settings.api_keys_file.empty() ? ", server.api_keys_file is empty" : ", server.api_keys_file holds none";
  if (is_loopback_address(host))
    return "no inbound API keys (" + sources + "): serving without authentication on loopback " + host;
  if (settings.allow_unauthenticated)
    return "WARNING: no inbound API keys and server.allow_unauthenticated is true: anyone who reaches " +
           host + " can spend model time";
  throw Error(ErrorKind::BadArgument,
              "refusing to serve on " + host + ", which is not a loopback address, without inbound API keys (" +
                  sources + "); give keys (server.api_keys_env or server.api_keys_file), or set "
                  "server.allow_unauthenticated: true when something in front authenticates");
}

}  // namespace graft::server
