// The one error type core modules throw: what went wrong, in the domain's
// words. Only the server knows what each kind means in HTTP (its status, the
// error body's type): server/error_mapping.cpp.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace graft {

enum class ErrorKind {
  BadArgument,          // a field, parameter or argument is missing, malformed or out of range
  Unauthenticated,      // no inbound API key, or a wrong one
  NotPermitted,         // the key is valid but may not do this (e.g. scene writes)
  NotFound,             // no such scene, object, class, frame, tool or route
  Conflict,             // the target's state forbids it (e.g. a file-owned scene)
  VersionMismatch,      // If-Match names another version than the current one
  TooLarge,             // a body, upload or archive beyond its configured limit
  UnsupportedEncoding,  // a content type or content coding the server does not read
  Unparseable,          // a question no question form matches, or lacking a part its module needs
  HeadersTooLarge,      // request header fields beyond their limit
  RateLimited,          // every place is taken (the model gate, the connection caps); details.retry_after_s
  Internal,             // a fault of the server itself
  DiskFull,             // the data directory's disk is full
  Upstream,             // the model server failed or replied with something unusable
  UpstreamTimeout,      // the model server did not reply in time
  Unavailable,          // the server cannot serve now (starting, shutting down); details.retry_after_s
  StoreUnavailable,     // the shared scene store is unreachable (details.retry_after_s)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message, nlohmann::json details = nullptr)
      : std::runtime_error(message), kind_(kind), message_(message), details_(std::move(details)) {}
  ErrorKind kind() const { return kind_; }
  // The whole message: what() stops at the first NUL, and messages quote client text.
  const std::string& message() const { return message_; }
  // Structured extras, e.g. the scene's classes for an unknown class.
  const nlohmann::json& details() const { return details_; }

 private:
  ErrorKind kind_;
  std::string message_;
  nlohmann::json details_;
};

}  // namespace graft
