// The one place where failures become HTTP responses. Every handler error,
// every HTTP-layer refusal (400, 413, 415, 431) and every unknown route or
// wrong method ends here, so all of them share the one error shape
// {"error": {"code", "type", "message", "details"?}} (docs/ARCHITECTURE.md, "Errors").
#pragma once

#include "http.h"

#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace graft::server {

// Thrown by the router when the path exists under other methods.
class MethodNotAllowed : public std::runtime_error {
 public:
  // `allow`: the Allow header's value, "GET, OPTIONS".
  MethodNotAllowed(const std::string& message, std::string allow)
      : std::runtime_error(message), allow_(std::move(allow)) {}
  const std::string& allow() const { return allow_; }

 private:
  std::string allow_;
};

// What each kind of error is in HTTP: its status, and the body's "type".
int http_status(ErrorKind kind);
const char* error_type(ErrorKind kind);

// A failure as HTTP states it: its status, the one error shape
// {"error": {"code", "type", "message", "details"?}}, and the headers that go
// with it (Retry-After, WWW-Authenticate, Allow). REST sends it; MCP's
// tools/call returns it as the tool's error result.
struct ErrorReply {
  int status = 500;
  nlohmann::json body;
  std::vector<std::pair<std::string, std::string>> headers;
};

// graft::Error -> its status and body (429 and 503 with Retry-After when
// the details say retry_after_s; 401 with WWW-Authenticate).
ErrorReply error_reply(const Error& error);
// Any exception: a graft::Error as above; a refused request byte (the bounded
// reader's InputError) -> 400 naming the field; MethodNotAllowed -> 405 with
// Allow; anything else, a stray nlohmann::json exception included -> 500
// server_error carrying `request_id` (the cause goes to the log, with the
// id, not to the client).
ErrorReply exception_reply(std::exception_ptr error, const std::string& request_id);

void send_exception(httplib::Response& res, std::exception_ptr error, const std::string& request_id);

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);

}  // namespace graft::server
