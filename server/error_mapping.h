// The one place where failures become HTTP responses. Every handler error,
// every HTTP-layer refusal (400, 413, 415, 431) and every unknown route or
// wrong method ends here, so all of them share the one error shape
// {"error": {"code", "type", "message", "details"?}} (docs/ARCHITECTURE.md, "Errors").
#pragma once

#include "http.h"

#include <exception>
#include <string>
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

// graft::Error -> its status and body; MethodNotAllowed -> 405 with Allow;
// nlohmann parse/type/range errors -> 400 naming the problem; anything else
// -> 500 server_error (the detail goes to the log, not to the client).
void send_exception(httplib::Response& res, std::exception_ptr error);
void send_error(httplib::Response& res, const Error& error);

void send_json(httplib::Response& res, const nlohmann::json& body, int status = 200);

}  // namespace graft::server
