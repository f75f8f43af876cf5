// Reading one HTTP/1.1 request off a socket, bounded in time and bytes: the
// head within a header count and byte budget, every framing, coding and media
// type check made before any body byte is read, and the body decoded (chunked,
// gzip) in pieces and counted against the body limit after decoding. A refusal
// is a graft::Error (400, 413, 415, 431) naming the setting at fault; after one
// the connection's remaining bytes are never read as another request.
#pragma once

#include "http.h"

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace graft::server {

using Clock = std::chrono::steady_clock;

// What a request's body may be: decided from its head, before any body byte
// is read, so that a route may allow more than the others.
struct BodyRules {
  std::size_t limit_bytes = 0;                    // decoded and on the wire
  const char* limit_setting = "server.body_limit_bytes";  // named in a 413 (a literal: no copy per request)
  int read_timeout_s = 0;                         // the whole request (head and body) must arrive in it
  bool archives = false;                          // application/x-tar is accepted besides JSON
};

struct IntakeLimits {
  std::size_t body_limit_bytes = 0;  // decoded and on the wire
  std::size_t max_header_count = 0;
  std::size_t max_header_bytes = 0;  // request line and header lines, CRLFs included
  int read_timeout_s = 0;            // the whole request (head and body) must arrive in it
  // The rules for one request from its checked head; empty: the limits above
  // and JSON bodies only. It may throw a refusal (a 401 before an upload is read).
  std::function<BodyRules(const httplib::Request& head)> body_rules;
};

// One connection's input: poll(2)-bounded reads against a deadline, bytes
// past the current request kept for the next one (pipelining).
class ConnectionInput {
 public:
  enum class Fill { Data, Closed, TimedOut };
  explicit ConnectionInput(int fd) : fd_(fd) {}

  // Reads whatever is available, waiting until `deadline` for at least one byte.
  Fill fill(Clock::time_point deadline);
  std::string_view pending() const {
    return std::string_view(buffer_).substr(start_);
  }
  void consume(std::size_t n);

 private:
  int fd_;
  std::string buffer_;
  std::size_t start_ = 0;
};

// The peer closed or reset the connection in the middle of a request.
struct ConnectionLost {};

// The checked head of a request.
struct RequestHead {
  enum class Framing { None, Length, Chunked };
  httplib::Request request;  // method, target, version, decoded path, params, headers
  Framing framing = Framing::None;
  std::size_t content_length = 0;
  bool gzip = false;
  bool keep_alive = false;        // HTTP/1.1 without "close", or 1.0 asking keep-alive
  bool expects_continue = false;  // send "100 Continue" before reading the body
  BodyRules body;                 // what the body may be (IntakeLimits::body_rules)
  bool archive = false;           // the body is a tar archive (Content-Type application/x-tar)
};

// application/x-tar or application/tar, parameters and case aside: the
// archives an admin route accepts (BodyRules::archives).
bool is_tar_media_type(const std::string& content_type);

// Reads and checks the head into `head` (method and path are set as soon as
// the request line is read, for the log). The body's deadline is
// head.body.read_timeout_s after the request's start. Throws graft::Error for a refused
// request, ConnectionLost when the peer goes away.
void read_head(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
               RequestHead& head);

// Reads the body into head.request.body, decoded. Throws like read_head.
void read_body(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
               RequestHead& head);

}  // namespace graft::server
