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
#include <exception>
#include <string>
#include <string_view>

#include "connection_settings.h"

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

// The rules for one request from its checked head (the front door's); empty:
// the IntakeLimits and JSON bodies only. It may throw a refusal (a 401 before
// an upload is read).
using BodyRulesFor = std::function<BodyRules(const httplib::Request& head)>;

// One connection's input: bytes received and not yet parsed, bytes past the
// current request kept for the next one (pipelining). The event loop receives
// without waiting (receive_now) and parses in buffered-only mode, where
// running out of bytes throws NeedMoreBytes instead of waiting; a worker
// reading a large upload waits on the socket with fill().
class ConnectionInput {
 public:
  enum class Fill { Data, Closed, TimedOut };
  enum class Receive { Data, Closed, Empty };
  explicit ConnectionInput(int fd) : fd_(fd) {}

  // Reads whatever is available, waiting until `deadline` for at least one
  // byte; in buffered-only mode throws NeedMoreBytes instead.
  Fill fill(Clock::time_point deadline);
  // One read of what the socket holds now, without waiting (Empty: nothing yet).
  Receive receive_now();
  void set_buffered_only(bool on) { buffered_only_ = on; }

  std::string_view pending() const {
    return std::string_view(buffer_).substr(start_);
  }
  void consume(std::size_t n);
  // A parse that ran out of bytes in buffered-only mode starts again from its mark.
  std::size_t mark() const { return start_; }
  void rewind(std::size_t mark) { start_ = mark; }

 private:
  void compact();

  int fd_;
  bool buffered_only_ = false;
  std::string buffer_;
  std::size_t start_ = 0;
};

// The bytes buffered so far end before the request does (buffered-only mode).
struct NeedMoreBytes {};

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
  BodyRules body;                 // what the body may be (read_head's body_rules)
  bool archive = false;           // the body is a tar archive (Content-Type application/x-tar)
};

// application/x-tar or application/tar, parameters and case aside: the
// archives an admin route accepts (BodyRules::archives).
bool is_tar_media_type(const std::string& content_type);

// Reads and checks the head into `head` (method and path are set as soon as
// the request line is read, for the log). The body's deadline is
// head.body.read_timeout_s after the request's start. Throws graft::Error for a refused
// request, ConnectionLost when the peer goes away.
void read_head(ConnectionInput& in, const IntakeLimits& limits, const BodyRulesFor& body_rules,
               Clock::time_point deadline, RequestHead& head);

// Reads the body into head.request.body, decoded. Throws like read_head.
void read_body(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
               RequestHead& head);

// One request assembled from a connection's bytes as they arrive, so that a
// worker is given the connection only once the request is complete: its head
// read and checked (body_rules included) and, for a body within
// server.body_limit_bytes, its last byte buffered (Content-Length counted, the
// chunked framing walked). A request whose body rules allow more (an admin
// upload) is complete once its head is: a worker reads its body (read_body).
// A refused head is complete too: the refusal is what is answered.
class PendingRequest {
 public:
  enum class Progress { NeedMore, Complete };

  // Parses what `in` holds (buffered-only: it never waits). `started` is when
  // the request's first byte came. After the head is read, continue_due()
  // says a "100 Continue" is to be sent now.
  Progress advance(ConnectionInput& in, const IntakeLimits& limits, const BodyRulesFor& body_rules);
  // When the request must be complete: the header deadline until the head is
  // read, then the whole-request deadline (read_timeout_s, or the route's).
  Clock::time_point deadline(const IntakeLimits& limits) const;
  // The deadline passed: the refusal naming the setting (the header deadline
  // or server.read_timeout_s).
  void refuse_late(const IntakeLimits& limits);
  // On a worker, once complete (or late): decodes the body into
  // head().request.body, reading from the socket only a body read there
  // (body_streams), or records its refusal. Throws ConnectionLost when the
  // peer goes away.
  void read_rest(ConnectionInput& in, const IntakeLimits& limits);

  bool continue_due() {
    const bool due = continue_due_;
    continue_due_ = false;
    return due;
  }
  bool head_read() const { return head_read_; }
  // The body is read on a worker instead of buffered first.
  bool body_streams(const IntakeLimits& limits) const;
  RequestHead& head() { return head_; }
  const std::exception_ptr& refusal() const { return refusal_; }
  Clock::time_point started() const { return started_; }
  void start(Clock::time_point at) { started_ = at; }

 private:
  bool body_buffered(std::string_view bytes, const IntakeLimits& limits);

  RequestHead head_;
  std::exception_ptr refusal_;
  Clock::time_point started_{};
  bool head_read_ = false;
  bool continue_due_ = false;
  // The chunked framing walked so far: where the next chunk-size line starts
  // (from the body's start), the chunk bytes before it, and the trailers.
  std::size_t chunk_offset_ = 0;
  std::size_t chunk_bytes_ = 0;
  bool in_trailers_ = false;
  std::size_t trailers_at_ = 0;
};

}  // namespace graft::server
