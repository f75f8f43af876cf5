#include "error_mapping.h"

#include <cstdio>

#include "common/json_input.h"

namespace graft::server {
using nlohmann::json;

namespace {

// nlohmann prefixes its messages with "[json.exception.type_error.302] ";
// the client needs only the sentence after it.
std::string without_json_prefix(const char* what) {
  std::string message(what);
  if (!message.empty() && message.front() == '[') {
    const auto end = message.find("] ");
    if (end != std::string::npos) return message.substr(end + 2);
  }
  return message;
}

}  // namespace

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  // Messages may echo client text; replace invalid UTF-8 instead of throwing.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, const Error& error) {
  send_json(res, error.to_json(), error.status());
  const json& details = error.details();
  // 429 and 503 may say when to come back (the model gate, the connection caps, the scene store).
  const bool retryable = error.kind() == ErrorKind::RateLimited || error.kind() == ErrorKind::Unavailable ||
                         error.kind() == ErrorKind::StoreUnavailable;
  if (retryable && details.is_object() && details.contains("retry_after_s"))
    res.set_header("Retry-After", details["retry_after_s"].dump());
  if (error.kind() == ErrorKind::Authentication) res.set_header("WWW-Authenticate", "Bearer realm=\"graft\"");
}

void send_exception(httplib::Response& res, std::exception_ptr error) {
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {
    send_error(res, e);
  } catch (const json_input::InputError& e) {
    // Request bytes the one reader refused; other origins (model replies,
    // scene and config files) convert the refusal before it gets here.
    send_error(res, Error(ErrorKind::InvalidRequest, e.what(), json{{"field", e.where()}}));
  } catch (const MethodNotAllowed& e) {
    json body = {{"error",
                  {{"code", 405}, {"type", "method_not_allowed_error"}, {"message", e.what()}}}};
    send_json(res, body, 405);
    res.set_header("Allow", e.allow());
  } catch (const json::parse_error& e) {
    send_error(res, Error(ErrorKind::InvalidRequest,
                          "request body is not valid JSON: " + without_json_prefix(e.what())));
  } catch (const json::exception& e) {
    send_error(res, Error(ErrorKind::InvalidRequest,
                          "invalid JSON value: " + without_json_prefix(e.what())));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: unhandled exception: %s\n", e.what());
    send_error(res, Error(ErrorKind::Internal, "internal server error"));
  } catch (...) {
    std::fprintf(stderr, "error: unhandled non-standard exception\n");
    send_error(res, Error(ErrorKind::Internal, "internal server error"));
  }
}

}  // namespace graft::server
