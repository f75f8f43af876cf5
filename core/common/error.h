// The one error type core modules throw. The server maps it to the OpenAI-style
// error body {"error": {"code", "type", "message", "details"?}}.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace graft {

enum class ErrorKind {
  InvalidRequest,   // 400 invalid_request_error
  Authentication,   // 401 authentication_error: no or a wrong inbound API key (WWW-Authenticate: Bearer)
  Forbidden,        // 403 permission_error: the key is valid but may not do this (e.g. scene writes)
  NotFound,         // 404 not_found_error
  Conflict,         // 409 conflict_error: the target's state forbids it (e.g. a file-owned scene)
  PreconditionFailed,  // 412 precondition_failed_error: If-Match names another version
  PayloadTooLarge,  // 413 payload_too_large
  UnsupportedMediaType,  // 415 unsupported_media_type_error (content type or coding)
  Unprocessable,    // 422 unprocessable_error (question could not be parsed)
  HeaderFieldsTooLarge,  // 431 header_fields_too_large_error
  RateLimited,      // 429 rate_limit_error (details.retry_after_s becomes Retry-After)
  Internal,         // 500 server_error
  InsufficientStorage,  // 507 insufficient_storage_error: the data directory's disk is full
  Upstream,         // 502 upstream_error
  UpstreamTimeout,  // 504 upstream_timeout
  Unavailable,      // 503 unavailable_error
  StoreUnavailable,  // 503 store_unavailable_error: the shared scene store is unreachable (details.retry_after_s)
};

inline int http_status(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::InvalidRequest: return 400;
    case ErrorKind::Authentication: return 401;
    case ErrorKind::Forbidden: return 403;
    case ErrorKind::NotFound: return 404;
    case ErrorKind::Conflict: return 409;
    case ErrorKind::PreconditionFailed: return 412;
    case ErrorKind::PayloadTooLarge: return 413;
    case ErrorKind::UnsupportedMediaType: return 415;
    case ErrorKind::Unprocessable: return 422;
    case ErrorKind::HeaderFieldsTooLarge: return 431;
    case ErrorKind::RateLimited: return 429;
    case ErrorKind::Internal: return 500;
    case ErrorKind::InsufficientStorage: return 507;
    case ErrorKind::Upstream: return 502;
    case ErrorKind::UpstreamTimeout: return 504;
    case ErrorKind::Unavailable: return 503;
    case ErrorKind::StoreUnavailable: return 503;
  }
  return 500;
}

inline const char* error_type(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::InvalidRequest: return "invalid_request_error";
    case ErrorKind::Authentication: return "authentication_error";
    case ErrorKind::Forbidden: return "permission_error";
    case ErrorKind::NotFound: return "not_found_error";
    case ErrorKind::Conflict: return "conflict_error";
    case ErrorKind::PreconditionFailed: return "precondition_failed_error";
    case ErrorKind::PayloadTooLarge: return "payload_too_large";
    case ErrorKind::UnsupportedMediaType: return "unsupported_media_type_error";
    case ErrorKind::Unprocessable: return "unprocessable_error";
    case ErrorKind::HeaderFieldsTooLarge: return "header_fields_too_large_error";
    case ErrorKind::RateLimited: return "rate_limit_error";
    case ErrorKind::Internal: return "server_error";
    case ErrorKind::InsufficientStorage: return "insufficient_storage_error";
    case ErrorKind::Upstream: return "upstream_error";
    case ErrorKind::UpstreamTimeout: return "upstream_timeout";
    case ErrorKind::Unavailable: return "unavailable_error";
    case ErrorKind::StoreUnavailable: return "store_unavailable_error";
  }
  return "server_error";
}

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message, nlohmann::json details = nullptr)
      : std::runtime_error(message), kind_(kind), message_(message), details_(std::move(details)) {}
  ErrorKind kind() const { return kind_; }
  // The whole message: what() stops at the first NUL, and messages quote client text.
  const std::string& message() const { return message_; }
  int status() const { return http_status(kind_); }
  // Structured extras, e.g. the scene's classes for an unknown class.
  const nlohmann::json& details() const { return details_; }

  nlohmann::json to_json() const {
    nlohmann::json body = {{"code", status()}, {"type", error_type(kind_)}, {"message", message_}};
    if (!details_.is_null()) body["details"] = details_;
    return {{"error", body}};
  }

 private:
  ErrorKind kind_;
  std::string message_;
  nlohmann::json details_;
};

}  // namespace graft
