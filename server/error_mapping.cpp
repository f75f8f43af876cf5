#include "error_mapping.h"

#include <cstdio>

#include "common/json_input.h"

namespace graft::server {
using nlohmann::json;

int http_status(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::BadArgument: return 400;
    case ErrorKind::Unauthenticated: return 401;
    case ErrorKind::NotPermitted: return 403;
    case ErrorKind::NotFound: return 404;
    case ErrorKind::Conflict: return 409;
    case ErrorKind::VersionMismatch: return 412;
    case ErrorKind::TooLarge: return 413;
    case ErrorKind::UnsupportedEncoding: return 415;
    case ErrorKind::Unparseable: return 422;
    case ErrorKind::HeadersTooLarge: return 431;
    case ErrorKind::RateLimited: return 429;
    case ErrorKind::Internal: return 500;
    case ErrorKind::DiskFull: return 507;
    case ErrorKind::Upstream: return 502;
    case ErrorKind::UpstreamTimeout: return 504;
    case ErrorKind::Unavailable: return 503;
    case ErrorKind::StoreUnavailable: return 503;
  }
  return 500;
}

const char* error_type(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::BadArgument: return "invalid_request_error";
    case ErrorKind::Unauthenticated: return "authentication_error";
    case ErrorKind::NotPermitted: return "permission_error";
    case ErrorKind::NotFound: return "not_found_error";
    case ErrorKind::Conflict: return "conflict_error";
    case ErrorKind::VersionMismatch: return "precondition_failed_error";
    case ErrorKind::TooLarge: return "payload_too_large";
    case ErrorKind::UnsupportedEncoding: return "unsupported_media_type_error";
    case ErrorKind::Unparseable: return "unprocessable_error";
    case ErrorKind::HeadersTooLarge: return "header_fields_too_large_error";
    case ErrorKind::RateLimited: return "rate_limit_error";
    case ErrorKind::Internal: return "server_error";
    case ErrorKind::DiskFull: return "insufficient_storage_error";
    case ErrorKind::Upstream: return "upstream_error";
    case ErrorKind::UpstreamTimeout: return "upstream_timeout";
    case ErrorKind::Unavailable: return "unavailable_error";
    case ErrorKind::StoreUnavailable: return "store_unavailable_error";
  }
  return "server_error";
}

json error_body(const Error& error) {
  json body = {{"code", http_status(error.kind())}, {"type", error_type(error.kind())}, {"message", error.message()}};
  if (!error.details().is_null()) body["details"] = error.details();
  return {{"error", body}};
}

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  // Messages may echo client text; replace invalid UTF-8 instead of throwing.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, const Error& error) {
  send_json(res, error_body(error), http_status(error.kind()));
  const json& details = error.details();
  // 429 and 503 may say when to come back (the model gate, the connection caps, the scene store).
  const bool retryable = error.kind() == ErrorKind::RateLimited || error.kind() == ErrorKind::Unavailable ||
                         error.kind() == ErrorKind::StoreUnavailable;
  if (retryable && details.is_object() && details.contains("retry_after_s"))
    res.set_header("Retry-After", details["retry_after_s"].dump());
  if (error.kind() == ErrorKind::Unauthenticated) res.set_header("WWW-Authenticate", "Bearer realm=\"graft\"");
}

void send_exception(httplib::Response& res, std::exception_ptr error, const std::string& request_id) {
  // A fault of the server: the client gets the id to quote, the log the cause.
  auto internal = [&](const std::string& cause) {
    std::fprintf(stderr, "error: request %s: unhandled exception: %s\n", request_id.c_str(), cause.c_str());
    send_error(res, Error(ErrorKind::Internal, "internal server error", json{{"request_id", request_id}}));
  };
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {
    send_error(res, e);
  } catch (const json_input::InputError& e) {
    // Request bytes the one reader refused; other origins (model replies,
    // scene and config files) convert the refusal before it gets here.
    send_error(res, Error(ErrorKind::BadArgument, e.what(), json{{"field", e.where()}}));
  } catch (const MethodNotAllowed& e) {
    json body = {{"error",
                  {{"code", 405}, {"type", "method_not_allowed_error"}, {"message", e.what()}}}};
    send_json(res, body, 405);
    res.set_header("Allow", e.allow());
  } catch (const json::exception& e) {
    // Request bodies are read by the bounded reader (InputError above): a
    // JSON exception here is the server misreading its own values.
    internal(std::string("JSON: ") + e.what());
  } catch (const std::exception& e) {
    internal(e.what());
  } catch (...) {
    internal("a non-standard exception");
  }
}

}  // namespace graft::server
