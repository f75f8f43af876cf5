#include "http_intake.h"

#include <poll.h>
#include <sys/socket.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <functional>
#include <vector>

#include "common/error.h"
#include "common/text.h"

namespace graft::server {

namespace {

constexpr std::size_t kReadChunk = 16 * 1024;
// A chunk-size line is hex digits and an extension nobody here reads.
constexpr std::size_t kChunkLineBytes = 1024;

Error bad_request(const std::string& message) { return Error(ErrorKind::BadArgument, message); }

Error body_too_large(std::size_t limit, const char* setting) {
  return Error(ErrorKind::TooLarge, "request body is larger than the limit of " +
                                               std::to_string(limit) + " bytes (" + std::string(setting) + ")");
}

Error head_too_large(const std::string& what, std::size_t limit, const char* setting) {
  return Error(ErrorKind::HeadersTooLarge,
               what + " over the limit of " + std::to_string(limit) + " (server." + setting + ")");
}

Error unsupported(const std::string& message) {
  return Error(ErrorKind::UnsupportedEncoding, message);
}

std::string late_request_message(const IntakeLimits& limits) {
  return "the request did not arrive in full within server.read_timeout_s (" +
         std::to_string(limits.read_timeout_s) + " s)";
}

// Fills `in` or throws: a request cut short is lost, one that is too slow is
// refused naming the deadline.
void fill_or_throw(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline) {
  switch (in.fill(deadline)) {
    case ConnectionInput::Fill::Data: return;
    case ConnectionInput::Fill::Closed: throw ConnectionLost{};
    case ConnectionInput::Fill::TimedOut: throw bad_request(late_request_message(limits));
  }
}

// One CRLF-terminated line of at most `budget` bytes (CRLF included), without
// its CRLF. A bare CR or LF is refused: lenient line endings are how two
// parsers of one stream come to disagree about where a request ends.
std::string read_line(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
                      std::size_t budget, const std::function<Error()>& too_long) {
  std::size_t scanned = 0;
  while (true) {
    const std::string_view pending = in.pending();
    const std::size_t lf = pending.find('\n', scanned);
    if (lf != std::string_view::npos) {
      if (lf + 1 > budget) throw too_long();
      if (lf == 0 || pending[lf - 1] != '\r') throw bad_request("a line ends in a bare LF");
      std::string line(pending.substr(0, lf - 1));
      if (line.find('\r') != std::string::npos) throw bad_request("a line holds a bare CR");
      in.consume(lf + 1);
      return line;
    }
    if (pending.size() >= budget) throw too_long();
    scanned = pending.size();
    fill_or_throw(in, limits, deadline);
  }
}

bool is_token_char(unsigned char c) {
  return std::isalnum(c) || std::strchr("!#$%&'*+-.^_`|~", c) != nullptr;
}

bool is_token(std::string_view s) {
  if (s.empty()) return false;
  for (unsigned char c : s)
    if (!is_token_char(c)) return false;
  return true;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The comma-separated elements of every field line named `name`, lower case.
std::vector<std::string> list_elements(const httplib::Headers& headers, const std::string& name) {
  std::vector<std::string> out;
  const auto range = headers.equal_range(name);
  for (auto it = range.first; it != range.second; ++it) {
    std::string_view rest = it->second;
    while (true) {
      const std::size_t comma = rest.find(',');
      const std::string_view element = text::trim(rest.substr(0, comma), text::kHttpSpace);
      if (!element.empty()) out.push_back(lower(element));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  return out;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// %XX decoded; an invalid escape stays as written. `plus_is_space` for queries.
std::string percent_decode(std::string_view s, bool plus_is_space) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && hex_value(s[i + 1]) >= 0 && hex_value(s[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hex_value(s[i + 1]) * 16 + hex_value(s[i + 2])));
      i += 2;
    } else {
      out.push_back(plus_is_space && s[i] == '+' ? ' ' : s[i]);
    }
  }
  return out;
}

void parse_target(const std::string& target, httplib::Request& req) {
  if (target.empty() || target.front() != '/')
    throw bad_request("the request target must be a path starting with '/'");
  for (unsigned char c : target)
    if (c <= 0x20 || c >= 0x7f) throw bad_request("the request target holds a byte that is not visible ASCII");
  const std::size_t question = target.find('?');
  req.path = percent_decode(std::string_view(target).substr(0, question), false);
  if (question == std::string::npos) return;
  std::string_view query = std::string_view(target).substr(question + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (!pair.empty()) {
      const std::size_t eq = pair.find('=');
      req.params.emplace(percent_decode(pair.substr(0, eq), true),
                         eq == std::string_view::npos ? "" : percent_decode(pair.substr(eq + 1), true));
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
}

void parse_request_line(const std::string& line, httplib::Request& req) {
  const std::size_t first = line.find(' ');
  const std::size_t second = first == std::string::npos ? first : line.find(' ', first + 1);
  if (second == std::string::npos || line.find(' ', second + 1) != std::string::npos)
    throw bad_request("malformed request line (expected: METHOD /path HTTP/1.1)");
  req.method = line.substr(0, first);
  if (!is_token(req.method)) throw bad_request("malformed request method");
  req.version = line.substr(second + 1);
  if (req.version != "HTTP/1.1" && req.version != "HTTP/1.0")
    throw bad_request("unsupported HTTP version (HTTP/1.1 and HTTP/1.0 are served)");
  req.target = line.substr(first + 1, second - first - 1);
  parse_target(req.target, req);
}

void parse_header_line(const std::string& line, httplib::Headers& headers) {
  const std::size_t colon = line.find(':');
  // No token before the colon also covers obs-fold (a line starting with
  // whitespace) and whitespace before the colon, both refused by RFC 9112.
  if (colon == std::string::npos || !is_token(std::string_view(line).substr(0, colon)))
    throw bad_request("malformed header line");
  const std::string_view value = text::trim(std::string_view(line).substr(colon + 1), text::kHttpSpace);
  for (unsigned char c : value) {
    if ((c < 0x20 && c != '\t') || c == 0x7f)
      throw bad_request("header '" + line.substr(0, colon) + "' holds a control character");
  }
  headers.emplace(line.substr(0, colon), std::string(value));
}

// Content-Length: digits only; a value over the limit is enough to refuse.
std::size_t parse_content_length(const std::string& text, const BodyRules& rules) {
  const std::size_t limit = rules.limit_bytes;
  if (text.empty()) throw bad_request("Content-Length is empty");
  std::size_t value = 0;
  for (char c : text) {
    if (c < '0' || c > '9')
      throw bad_request("Content-Length '" + text + "' is not a decimal byte count");
  }
  for (char c : text) {
    value = value * 10 + static_cast<std::size_t>(c - '0');
    if (value > limit) throw body_too_large(limit, rules.limit_setting);
  }
  return value;
}

bool is_json_media_type(const std::string& content_type) {
  const std::string type = lower(text::trim(std::string_view(content_type).substr(0, content_type.find(';')), text::kHttpSpace));
  const std::size_t slash = type.find('/');
  if (slash == std::string::npos || !is_token(std::string_view(type).substr(0, slash)) ||
      !is_token(std::string_view(type).substr(slash + 1)))
    return false;
  if (type == "application/json") return true;
  return type.size() > slash + 6 && type.compare(type.size() - 5, 5, "+json") == 0;
}

// Framing, coding and media type, decided from the head alone.

void check_head(RequestHead& head) {
  const httplib::Request& req = head.request;
  const bool http11 = req.version == "HTTP/1.1";
  const std::size_t hosts = req.get_header_value_count("Host");
  if (hosts > 1) throw bad_request("more than one Host header");
  if (http11 && hosts == 0) throw bad_request("an HTTP/1.1 request needs a Host header");

  const std::size_t lengths = req.get_header_value_count("Content-Length");
  const std::size_t transfer_codings = req.get_header_value_count("Transfer-Encoding");
  if (lengths > 1) throw bad_request("more than one Content-Length header");
  if (transfer_codings > 0) {
    if (lengths > 0)
      throw bad_request("both Transfer-Encoding and Content-Length: the body's end is ambiguous");
    if (!http11) throw bad_request("Transfer-Encoding in an HTTP/1.0 request");
    const std::vector<std::string> codings = list_elements(req.headers, "Transfer-Encoding");
    if (codings.size() != 1 || codings[0] != "chunked")
      throw bad_request("Transfer-Encoding '" + req.get_header_value("Transfer-Encoding") +
                        "' is not supported (only chunked)");
    head.framing = RequestHead::Framing::Chunked;
  } else if (lengths == 1) {
    head.content_length = parse_content_length(req.get_header_value("Content-Length"), head.body);
    head.framing = RequestHead::Framing::Length;
  }

  int gzip_layers = 0;
  for (const std::string& coding : list_elements(req.headers, "Content-Encoding")) {
    if (coding == "gzip" || coding == "x-gzip") {
      ++gzip_layers;
    } else if (coding != "identity") {
      throw unsupported("Content-Encoding '" + coding + "' is not supported (identity or gzip)");
    }
  }
  if (gzip_layers > 1) throw unsupported("Content-Encoding: only one gzip layer is supported");
  head.gzip = gzip_layers == 1;

  const bool has_body = head.framing == RequestHead::Framing::Chunked ||
                        (head.framing == RequestHead::Framing::Length && head.content_length > 0);
  if (has_body) {
    if (req.get_header_value_count("Content-Type") > 1)
      throw bad_request("more than one Content-Type header");
    // Form and text bodies are refused too: a hostile web page can send those
    // cross-origin without a preflight, but not application/json.
    const std::string type = req.get_header_value("Content-Type");
    head.archive = head.body.archives && is_tar_media_type(type);
    if (!head.archive && !is_json_media_type(type))
      throw unsupported(std::string("a request body must be JSON (Content-Type: application/json") +
                        (head.body.archives ? ") or a tar archive (application/x-tar" : "") + "), got '" +
                        type + "'");
  }

  head.keep_alive = http11;
  for (const std::string& option : list_elements(req.headers, "Connection")) {
    if (option == "close") head.keep_alive = false;
    if (option == "keep-alive" && !http11) head.keep_alive = true;
  }
  const std::vector<std::string> expectations = list_elements(req.headers, "Expect");
  head.expects_continue = http11 && has_body && expectations.size() == 1 &&
                          expectations[0] == "100-continue";
}

// Collects decoded body bytes, inflating gzip in bounded steps so a small
// compressed body cannot expand past the limit in memory.
class BodySink {
 public:
  BodySink(std::string& body, const BodyRules& rules, bool gzip)
      : body_(body), limit_(rules.limit_bytes), setting_(rules.limit_setting), gzip_(gzip) {
    if (gzip_ && inflateInit2(&stream_, 16 + MAX_WBITS) != Z_OK)
      throw Error(ErrorKind::Internal, "cannot start a gzip decoder");
  }
  ~BodySink() {
    if (gzip_) inflateEnd(&stream_);
  }
  BodySink(const BodySink&) = delete;
  BodySink& operator=(const BodySink&) = delete;

  void write(std::string_view bytes) {
    if (bytes.empty()) return;
    if (!gzip_) {
      if (body_.size() + bytes.size() > limit_) throw body_too_large(limit_, setting_);
      body_.append(bytes);
      return;
    }
    if (ended_) throw bad_request("bytes after the end of the gzip body");
    received_ = true;
    stream_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    stream_.avail_in = static_cast<uInt>(bytes.size());  // at most one read chunk
    char out[kReadChunk];
    do {
      stream_.next_out = reinterpret_cast<Bytef*>(out);
      stream_.avail_out = sizeof out;
      const int status = inflate(&stream_, Z_NO_FLUSH);
      const std::size_t produced = sizeof out - stream_.avail_out;
      if (body_.size() + produced > limit_) throw body_too_large(limit_, setting_);
      body_.append(out, produced);
      if (status == Z_STREAM_END) {
        ended_ = true;
        if (stream_.avail_in > 0) throw bad_request("bytes after the end of the gzip body");
        return;
      }
      if (status == Z_BUF_ERROR) return;  // needs more input
      if (status != Z_OK)
        throw bad_request(std::string("the gzip body is corrupt: ") +
                          (stream_.msg ? stream_.msg : "inflate failed"));
    } while (stream_.avail_in > 0 || stream_.avail_out == 0);
  }

  void finish() const {
    if (gzip_ && received_ && !ended_) throw bad_request("the gzip body is truncated");
  }

 private:
  std::string& body_;
  std::size_t limit_;
  const char* setting_;
  bool gzip_;
  z_stream stream_{};
  bool received_ = false;
  bool ended_ = false;
};

// Moves `count` body bytes from the connection into `sink`.
void copy_bytes(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
                std::size_t count, BodySink& sink) {
  while (count > 0) {
    if (in.pending().empty()) fill_or_throw(in, limits, deadline);
    const std::string_view piece = in.pending().substr(0, std::min(count, kReadChunk));
    sink.write(piece);
    in.consume(piece.size());
    count -= piece.size();
  }
}

// A chunk's size, refused when it does not fit in what is `left` of the body
// limit (the message names the limit in force, not what is left of it).
std::size_t parse_chunk_size(const std::string& line, std::size_t left, const BodyRules& rules) {
  const std::string_view digits = std::string_view(line).substr(0, line.find(';'));
  if (digits.empty() || digits.size() > 16) throw bad_request("malformed chunk size line");
  std::size_t size = 0;
  for (char c : digits) {
    if (hex_value(c) < 0) throw bad_request("malformed chunk size line");
    size = size * 16 + static_cast<std::size_t>(hex_value(c));
    if (size > left) throw body_too_large(rules.limit_bytes, rules.limit_setting);
  }
  return size;
}

}  // namespace

void ConnectionInput::compact() {
  if (start_ == buffer_.size()) {
    buffer_.clear();
    start_ = 0;
  } else if (start_ > kReadChunk && start_ > buffer_.size() / 2) {
    buffer_.erase(0, start_);
    start_ = 0;
  }
}

ConnectionInput::Fill ConnectionInput::fill(Clock::time_point deadline) {
  if (buffered_only_) throw NeedMoreBytes{};
  while (true) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return Fill::TimedOut;
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) return Fill::TimedOut;
    if (ready < 0) return Fill::Closed;
    switch (receive_now()) {
      case Receive::Data: return Fill::Data;
      case Receive::Closed: return Fill::Closed;
      case Receive::Empty: continue;
    }
  }
}

ConnectionInput::Receive ConnectionInput::receive_now() {
  compact();
  char chunk[kReadChunk];
  while (true) {
    const ssize_t n = recv(fd_, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      return Receive::Data;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return Receive::Empty;
    return Receive::Closed;
  }
}

void ConnectionInput::consume(std::size_t n) { start_ += std::min(n, buffer_.size() - start_); }

bool is_tar_media_type(const std::string& content_type) {
  const std::string type = lower(text::trim(std::string_view(content_type).substr(0, content_type.find(';')), text::kHttpSpace));
  return type == "application/x-tar" || type == "application/tar";
}

void read_head(ConnectionInput& in, const IntakeLimits& limits, const BodyRulesFor& body_rules,
               Clock::time_point deadline, RequestHead& head) {
  std::size_t budget = limits.max_header_bytes;
  const auto too_long = [&] {
    return head_too_large("request line and headers", limits.max_header_bytes, "max_header_bytes");
  };
  std::string line;
  do {  // RFC 9112 lets a server skip empty lines before a request line
    line = read_line(in, limits, deadline, budget, too_long);
    budget -= line.size() + 2;
  } while (line.empty());
  parse_request_line(line, head.request);

  std::size_t count = 0;
  while (true) {
    line = read_line(in, limits, deadline, budget, too_long);
    budget -= line.size() + 2;
    if (line.empty()) break;
    if (++count > limits.max_header_count)
      throw head_too_large("header count", limits.max_header_count, "max_header_count");
    parse_header_line(line, head.request.headers);
  }
  head.body = body_rules ? body_rules(head.request)
                         : BodyRules{limits.body_limit_bytes, "server.body_limit_bytes", limits.read_timeout_s, false};
  check_head(head);
}

void read_body(ConnectionInput& in, const IntakeLimits& limits, Clock::time_point deadline,
               RequestHead& head) {
  std::string& body = head.request.body;
  BodySink sink(body, head.body, head.gzip);
  if (head.framing == RequestHead::Framing::Length) {
    copy_bytes(in, limits, deadline, head.content_length, sink);
  } else if (head.framing == RequestHead::Framing::Chunked) {
    const auto chunk_line_too_long = [] { return bad_request("chunk size line too long"); };
    std::size_t wire_bytes = 0;
    while (true) {
      const std::size_t size = parse_chunk_size(
          read_line(in, limits, deadline, kChunkLineBytes, chunk_line_too_long),
          head.body.limit_bytes - wire_bytes, head.body);
      if (size == 0) break;
      wire_bytes += size;
      copy_bytes(in, limits, deadline, size, sink);
      while (in.pending().size() < 2) fill_or_throw(in, limits, deadline);
      if (in.pending().substr(0, 2) != "\r\n") throw bad_request("chunk data not followed by CRLF");
      in.consume(2);
    }
    // Trailer fields are read and dropped, within the header budgets.
    std::size_t budget = limits.max_header_bytes;
    std::size_t count = 0;
    const auto too_long = [&] {
      return head_too_large("trailer fields", limits.max_header_bytes, "max_header_bytes");
    };
    while (true) {
      const std::string line = read_line(in, limits, deadline, budget, too_long);
      if (line.empty()) break;
      budget -= line.size() + 2;
      if (++count > limits.max_header_count)
        throw head_too_large("trailer count", limits.max_header_count, "max_header_count");
      httplib::Headers ignored;
      parse_header_line(line, ignored);
    }
  }
  sink.finish();
}

PendingRequest::Progress PendingRequest::advance(ConnectionInput& in, const IntakeLimits& limits,
                                                const BodyRulesFor& body_rules) {
  in.set_buffered_only(true);
  if (!head_read_) {
    if (in.pending().empty()) return Progress::NeedMore;
    const std::size_t mark = in.mark();
    try {
      read_head(in, limits, body_rules, Clock::time_point::max(), head_);
    } catch (const NeedMoreBytes&) {
      in.rewind(mark);
      head_ = RequestHead();
      return Progress::NeedMore;
    } catch (...) {
      refusal_ = std::current_exception();
      return Progress::Complete;
    }
    head_read_ = true;
    continue_due_ = head_.expects_continue;
  }
  return body_streams(limits) || body_buffered(in.pending(), limits) ? Progress::Complete
                                                                     : Progress::NeedMore;
}

bool PendingRequest::body_streams(const IntakeLimits& limits) const {
  return head_read_ && !refusal_ && (head_.archive || head_.body.limit_bytes > limits.body_limit_bytes);
}

// True once `bytes` (from the body's first byte) hold the whole body, or the
// framing is already wrong: read_body then refuses it without waiting.
bool PendingRequest::body_buffered(std::string_view bytes, const IntakeLimits& limits) {
  if (head_.framing == RequestHead::Framing::None) return true;
  if (head_.framing == RequestHead::Framing::Length) return bytes.size() >= head_.content_length;
  while (true) {
    const std::string_view rest = bytes.substr(std::min(chunk_offset_, bytes.size()));
    const std::size_t lf = rest.find('\n');
    if (lf == std::string_view::npos)
      return rest.size() >= (in_trailers_ ? limits.max_header_bytes : kChunkLineBytes);
    if (lf == 0 || rest[lf - 1] != '\r') return true;
    if (in_trailers_) {
      if (lf == 1) return true;  // the empty line that ends the trailers
      chunk_offset_ += lf + 1;
      if (chunk_offset_ - trailers_at_ > limits.max_header_bytes) return true;
      continue;
    }
    std::size_t size = 0;
    try {
      size = parse_chunk_size(std::string(rest.substr(0, lf - 1)), head_.body.limit_bytes - chunk_bytes_, head_.body);
    } catch (const Error&) {
      return true;
    }
    if (size == 0) {
      in_trailers_ = true;
      chunk_offset_ += lf + 1;
      trailers_at_ = chunk_offset_;
      continue;
    }
    const std::size_t next = chunk_offset_ + lf + 1 + size + 2;  // the data and its CRLF
    if (next > bytes.size()) return false;
    chunk_offset_ = next;
    chunk_bytes_ += size;
  }
}

Clock::time_point PendingRequest::deadline(const IntakeLimits& limits) const {
  const int seconds = head_read_ ? head_.body.read_timeout_s
                                 : std::min(limits.header_timeout_s, limits.read_timeout_s);
  return started_ + std::chrono::seconds(seconds);
}

void PendingRequest::refuse_late(const IntakeLimits& limits) {
  const bool header_deadline = !head_read_ && limits.header_timeout_s < limits.read_timeout_s;
  refusal_ = std::make_exception_ptr(bad_request(
      header_deadline ? "the request head did not arrive in full within server.header_timeout_s (" +
                            std::to_string(limits.header_timeout_s) + " s)"
                      : late_request_message(limits)));
}

void PendingRequest::read_rest(ConnectionInput& in, const IntakeLimits& limits) {
  if (refusal_) return;
  // A body that is not read here was buffered whole: it never waits.
  in.set_buffered_only(!body_streams(limits));
  try {
    read_body(in, limits, started_ + std::chrono::seconds(head_.body.read_timeout_s), head_);
  } catch (const ConnectionLost&) {
    throw;
  } catch (const NeedMoreBytes&) {
    refusal_ = std::make_exception_ptr(
        Error(ErrorKind::Internal, "the request was taken for complete before its body ended"));
  } catch (...) {
    refusal_ = std::current_exception();
  }
}

}  // namespace graft::server
