#include "error_mapping.h"

#include <cstdio>

#include "common/json_input.h"
#include "wire/wire.h"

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

ErrorReply error_reply(const Error& error) {
  ErrorReply reply;
  reply.status = http_status(error.kind());
  json body = {{"code", reply.status}, {"type", error_type(error.kind())}, {"message", error.message()}};
  if (!error.details().empty()) body["details"] = wire::to_json(error.details());
  reply.body = {{"error", std::move(body)}};
  // 429 and 503 may say when to come back (the model gate, the connection caps, the scene store).
  const bool retryable = error.kind() == ErrorKind::RateLimited || error.kind() == ErrorKind::Unavailable ||
                         error.kind() == ErrorKind::StoreUnavailable;
  if (const DetailValue* after = error.details().find("retry_after_s"); retryable && after)
    reply.headers.emplace_back("Retry-After", wire::to_json(*after).dump());
  if (error.kind() == ErrorKind::Unauthenticated) reply.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"graft\"");
  return reply;
}

ErrorReply exception_reply(std::exception_ptr error, const std::string& request_id) {
  // A fault of the server: the client gets the id to quote, the log the cause.
  auto internal = [&](const std::string& cause) {
    std::fprintf(stderr, "error: request %s: unhandled exception: %s\n", request_id.c_str(), cause.c_str());
    return error_reply(Error(ErrorKind::Internal, "internal server error", Details{{"request_id", request_id}}));
  };
  try {
    std::rethrow_exception(error);
  } catch (const Error& e) {
    return error_reply(e);
  } catch (const json_input::InputError& e) {
    // Request bytes the one reader refused; other origins (model replies,
    // scene and config files) convert the refusal before it gets here.
    return error_reply(Error(ErrorKind::BadArgument, e.what(), Details{{"field", e.where()}}));
  } catch (const MethodNotAllowed& e) {
    ErrorReply reply;
    reply.status = 405;
    reply.body = {{"error", {{"code", 405}, {"type", "method_not_allowed_error"}, {"message", e.what()}}}};
    reply.headers.emplace_back("Allow", e.allow());
    return reply;
  } catch (const json::exception& e) {
    // Request bodies are read by the bounded reader (InputError above): a
    // JSON exception here is the server misreading its own values.
    return internal(std::string("JSON: ") + e.what());
  } catch (const std::exception& e) {
    return internal(e.what());
  } catch (...) {
    return internal("a non-standard exception");
  }
}

void send_json(httplib::Response& res, const json& body, int status) {
  res.status = status;
  // Messages may echo client text; replace invalid UTF-8 instead of throwing.
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}


namespace {

void send_error_reply(httplib::Response& res, const ErrorReply& reply) {
  send_json(res, reply.body, reply.status);
  for (const auto& [name, value] : reply.headers) res.set_header(name, value);
}

}  // namespace

void send_exception(httplib::Response& res, std::exception_ptr error, const std::string& request_id) {
  send_error_reply(res, exception_reply(std::move(error), request_id));
}

}  // namespace graft::server
