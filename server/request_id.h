// X-Request-Id: every request gets one, returned on its response (errors
// included), written in its access log line and sent to the model server with
// each model call, so one id follows a request through both logs. A client's
// own id is kept when it is 1 to 128 bytes of visible ASCII (no space or
// control byte, so it is one field of the log line); anything else, or more
// than one X-Request-Id header, is replaced by a generated one.
#pragma once

#include "http.h"

#include <cstddef>
#include <string>
#include <string_view>

namespace graft::server::request_id {

inline constexpr const char* kHeader = "X-Request-Id";
inline constexpr std::size_t kMaxBytes = 128;

bool acceptable(std::string_view id);
// 128 random bits as 32 lower-case hex digits.
std::string generate();
// Keeps the request's X-Request-Id when it is one acceptable header, else
// puts a generated one in its place; returns it (a reference into the
// request's headers, valid while they are not changed).
const std::string& assign(httplib::Request& request);

}  // namespace graft::server::request_id
