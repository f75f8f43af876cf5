// Hostile HTTP-level input against the real graft-server binary, sent over a
// raw loopback socket (framing cases need bytes no HTTP client would send).
// Every case asserts the exact status and error shape, that a refused request
// closes its connection with exactly one response (nothing after it is parsed
// as a second request), and that /health still answers on a new connection.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <functional>
#include <map>
#include <thread>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kBodyLimit = 1 << 20;
constexpr int kHeaderCount = 50;
constexpr int kHeaderBytes = 8192;
const std::string kCount = "/v1/scenes/test_apartment/tools/count";

// Produces the request's bytes piece by piece (big bodies are never built
// whole); an empty piece means done.
using Source = std::function<std::string()>;

Source bytes(std::string data) {
  return [data = std::move(data), done = false]() mutable {
    if (done) return std::string();
    done = true;
    return data;
  };
}

// `head` once, then `piece` `times` times, then `tail`.
Source repeated(std::string head, std::string piece, std::size_t times, std::string tail) {
  std::size_t step = 0;
  return [=]() mutable {
    ++step;
    if (step == 1) return head;
    if (step <= times + 1) return piece;
    if (step == times + 2) return tail;
    return std::string();
  };
}

struct RawResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // lower-case names
  std::string body;
};

struct Exchange {
  std::vector<RawResponse> responses;  // final responses, 1xx left out
  bool continued = false;              // a 100 Continue came first
  bool closed_by_server = false;
  std::string rest;  // bytes after the last complete response
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Splits complete responses off the front of `raw`.
void parse_responses(std::string& raw, Exchange& out) {
  while (true) {
    const std::size_t end = raw.find("\r\n\r\n");
    if (end == std::string::npos || raw.rfind("HTTP/1.1 ", 0) != 0) return;
    RawResponse r;
    r.status = std::atoi(raw.c_str() + 9);
    std::size_t line = raw.find("\r\n") + 2;
    while (line < end) {
      const std::size_t next = raw.find("\r\n", line);
      const std::string field = raw.substr(line, next - line);
      const std::size_t colon = field.find(':');
      r.headers[lower(field.substr(0, colon))] = field.substr(colon + 2);
      line = next + 2;
    }
    const std::size_t length =
        r.headers.count("content-length") ? std::stoul(r.headers["content-length"]) : 0;
    if (raw.size() < end + 4 + length) return;
    r.body = raw.substr(end + 4, length);
    raw.erase(0, end + 4 + length);
    if (r.status == 100) {
      out.continued = true;
    } else {
      out.responses.push_back(std::move(r));
    }
  }
}

int connect_to(int port) {
  const int sock = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(sock);
    return -1;
  }
  return sock;
}

// How a case's bytes go out.
struct Pace {
  std::chrono::milliseconds trickle{0};  // > 0: one byte per interval...
  std::size_t trickle_after = 0;         // ...after this many sent at once
};

// Sends the source while reading what comes back, until `want` responses
// arrived (and, with `until_close`, the server closed the connection).
Exchange exchange(int port, Source source, std::size_t want, bool until_close = false,
                  Pace pace = {}) {
  Exchange out;
  const int sock = connect_to(port);
  if (sock < 0) return out;
  std::string pending = source();
  std::string raw;
  bool sending = true;
  std::size_t sent = 0;
  auto next_send = Clock::now();
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < give_up && (until_close || out.responses.size() < want)) {
    if (sending && pending.empty()) pending = source();
    if (pending.empty()) sending = false;
    const bool may_send = sending && Clock::now() >= next_send;
    pollfd p{sock, static_cast<short>(POLLIN | (may_send ? POLLOUT : 0)), 0};
    if (poll(&p, 1, pace.trickle.count() > 0 ? 10 : 100) < 0) break;
    if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
      char buffer[65536];
      const ssize_t n = recv(sock, buffer, sizeof buffer, MSG_DONTWAIT);
      if (n > 0) {
        raw.append(buffer, static_cast<std::size_t>(n));
        parse_responses(raw, out);
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        out.closed_by_server = true;
        break;
      }
    }
    if (may_send && (p.revents & POLLOUT)) {
      const bool slow = pace.trickle.count() > 0 && sent >= pace.trickle_after;
      const std::size_t size =
          slow ? 1 : std::min(pending.size(), pace.trickle.count() > 0 ? pace.trickle_after - sent : pending.size());
      const ssize_t n = send(sock, pending.data(), size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n > 0) {
        pending.erase(0, static_cast<std::size_t>(n));
        sent += static_cast<std::size_t>(n);
        if (slow) next_send = Clock::now() + pace.trickle;
      } else if (errno != EAGAIN && errno != EINTR) {
        sending = false;  // the server stopped reading: its answer may still come
      }
    }
  }
  out.rest = raw;
  close(sock);
  return out;
}

std::string gzip(const std::string& data) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 9, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, data.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// `mib` MiB of spaces (valid JSON padding around "{}"), gzipped without
// holding them: a few hundred KB on the wire.
std::string gzip_bomb(std::size_t mib) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 9, Z_DEFAULT_STRATEGY);
  const std::string block(1 << 20, ' ');
  std::string out;
  char buffer[1 << 16];
  for (std::size_t i = 0; i <= mib; ++i) {
    const bool last = i == mib;
    const std::string input = last ? "{}" : block;
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(input.data()));
    z.avail_in = static_cast<uInt>(input.size());
    do {
      z.next_out = reinterpret_cast<Bytef*>(buffer);
      z.avail_out = sizeof buffer;
      deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
      out.append(buffer, sizeof buffer - z.avail_out);
    } while (z.avail_out == 0);
  }
  deflateEnd(&z);
  return out;
}

template <std::size_t N>
std::string literal(const char (&text)[N]) {  // keeps embedded NUL bytes
  return std::string(text, N - 1);
}

std::string hex(std::size_t n) {
  char text[32];
  std::snprintf(text, sizeof text, "%zx", n);
  return text;
}

std::string chunked(const std::string& body) {
  return hex(body.size()) + "\r\n" + body + "\r\n0\r\n\r\n";
}

// A POST to the count tool with the given extra header lines and body.
std::string post_count(const std::string& headers, const std::string& body) {
  return "POST " + kCount + " HTTP/1.1\r\nHost: localhost\r\n" + headers + "\r\n" + body;
}

std::string json_post(const std::string& body) {
  return post_count("Content-Type: application/json\r\nContent-Length: " +
                        std::to_string(body.size()) + "\r\n",
                    body);
}

std::string many_headers(std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) out += "X-F" + std::to_string(i) + ": v\r\n";
  return out;
}

struct Case {
  std::string name;
  std::function<Source()> request;  // built when run, so big inputs live briefly
  int status;
  std::string type;    // error type; empty for a success
  std::string needle;  // in the error message
  Pace pace{};
  std::size_t responses = 1;
};

Case refused(std::string name, std::string request, int status, std::string type, std::string needle) {
  return {std::move(name), [request] { return bytes(request); }, status, std::move(type),
          std::move(needle)};
}

Case answered(std::string name, std::string request, int status, std::size_t responses = 1) {
  return {std::move(name), [request] { return bytes(request); }, status, "", "", {}, responses};
}

const char* kBad = "invalid_request_error";
const char* kMedia = "unsupported_media_type_error";
const char* kLarge = "payload_too_large";
const char* kHeaders = "header_fields_too_large_error";

std::vector<Case> cases() {
  const std::string gzip_ok = gzip("{\"class\": \"chair\"}");
  const std::string bomb = gzip_bomb(300);
  const std::string form_9k = "{\"class\": \"" + std::string(9000, 'x') + "\"}";
  const std::string slow_body = "{\"class\":           \"chair\"}";
  const std::string slow_post = json_post(slow_body);
  const std::string smuggled = "GET /v2/smuggled HTTP/1.1\r\nHost: localhost\r\n\r\n";
  std::vector<Case> c = {
      // Content-Length framing
      refused("length_not_a_number", post_count("Content-Type: application/json\r\nContent-Length: abc\r\n", "{}"), 400, kBad, "Content-Length 'abc'"),
      refused("length_negative", post_count("Content-Type: application/json\r\nContent-Length: -1\r\n", "{}"), 400, kBad, "Content-Length '-1'"),
      refused("length_plus_sign", post_count("Content-Type: application/json\r\nContent-Length: +2\r\n", "{}"), 400, kBad, "Content-Length '+2'"),
      refused("length_hex", post_count("Content-Type: application/json\r\nContent-Length: 0x2\r\n", "{}"), 400, kBad, "Content-Length '0x2'"),
      refused("length_exponent", post_count("Content-Type: application/json\r\nContent-Length: 2e0\r\n", "{}"), 400, kBad, "Content-Length '2e0'"),
      refused("length_inner_space", post_count("Content-Type: application/json\r\nContent-Length: 1 1\r\n", "{}"), 400, kBad, "Content-Length '1 1'"),
      refused("length_empty", post_count("Content-Type: application/json\r\nContent-Length:\r\n", "{}"), 400, kBad, "Content-Length is empty"),
      refused("length_list", post_count("Content-Type: application/json\r\nContent-Length: 2, 2\r\n", "{}"), 400, kBad, "Content-Length '2, 2'"),
      refused("length_conflicting", post_count("Content-Type: application/json\r\nContent-Length: 2\r\nContent-Length: 40\r\n", "{}" + smuggled), 400, kBad, "more than one Content-Length"),
      refused("length_repeated_equal", post_count("Content-Type: application/json\r\nContent-Length: 2\r\nContent-Length: 2\r\n", "{}"), 400, kBad, "more than one Content-Length"),
      refused("length_zero_then_body_smuggles", post_count("Content-Type: application/json\r\nContent-Length: 0\r\nContent-Length: 39\r\n", smuggled), 400, kBad, "more than one Content-Length"),
      refused("length_overflows_64_bits", post_count("Content-Type: application/json\r\nContent-Length: 99999999999999999999999999\r\n", "{}"), 413, kLarge, "server.body_limit_bytes"),
      refused("length_over_limit", post_count("Content-Type: application/json\r\nContent-Length: " + std::to_string(kBodyLimit + 1) + "\r\n", "{}"), 413, kLarge, std::to_string(kBodyLimit)),
      refused("expect_continue_over_limit", post_count("Content-Type: application/json\r\nExpect: 100-continue\r\nContent-Length: " + std::to_string(kBodyLimit + 1) + "\r\n", ""), 413, kLarge, "server.body_limit_bytes"),
      // Transfer-Encoding and smuggling
      refused("cl_te_smuggling", post_count("Content-Type: application/json\r\nContent-Length: 6\r\nTransfer-Encoding: chunked\r\n", "0\r\n\r\nG"), 400, kBad, "both Transfer-Encoding and Content-Length"),
      refused("te_cl_smuggling", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\nContent-Length: 3\r\n", "8\r\nSMUGGLED\r\n0\r\n\r\n"), 400, kBad, "both Transfer-Encoding and Content-Length"),
      refused("te_obfuscated_second_header", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\nTransfer-Encoding: x\r\n", chunked("{}")), 400, kBad, "only chunked"),
      refused("te_gzip", post_count("Content-Type: application/json\r\nTransfer-Encoding: gzip\r\n", "{}"), 400, kBad, "only chunked"),
      refused("te_chunked_twice", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked, chunked\r\n", chunked("{}")), 400, kBad, "only chunked"),
      refused("te_misspelt", post_count("Content-Type: application/json\r\nTransfer-Encoding: xchunked\r\n", chunked("{}")), 400, kBad, "only chunked"),
      refused("te_space_before_colon", post_count("Content-Type: application/json\r\nTransfer-Encoding : chunked\r\n", chunked("{}")), 400, kBad, "malformed header line"),
      refused("te_in_http10", "POST " + kCount + " HTTP/1.0\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked("{}"), 400, kBad, "HTTP/1.0"),
      refused("obs_fold_header", post_count("Content-Type: application/json\r\nX-Long: a\r\n b\r\nContent-Length: 2\r\n", "{}"), 400, kBad, "malformed header line"),
      refused("bare_lf_lines", "GET /health HTTP/1.1\nHost: localhost\n\n", 400, kBad, "bare LF"),
      refused("bare_cr_in_header", "GET /health HTTP/1.1\r\nHost: localhost\r\nX-A: b\rc\r\n\r\n", 400, kBad, "bare CR"),
      refused("nul_in_header_value", literal("GET /health HTTP/1.1\r\nHost: localhost\r\nX-A: a\0b\r\n\r\n"), 400, kBad, "control character"),
      refused("nul_in_raw_path", literal("GET /hea\0lth HTTP/1.1\r\nHost: localhost\r\n\r\n"), 400, kBad, "visible ASCII"),
      refused("space_in_target", "GET /a b HTTP/1.1\r\nHost: localhost\r\n\r\n", 400, kBad, "malformed request line"),
      refused("http2_version", "GET /health HTTP/2.0\r\nHost: localhost\r\n\r\n", 400, kBad, "unsupported HTTP version"),
      refused("tls_hello_on_plain_port", literal("\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n"), 400, kBad, "malformed request line"),
      refused("absolute_form_target", "GET http://t/health HTTP/1.1\r\nHost: localhost\r\n\r\n", 400, kBad, "starting with '/'"),
      refused("missing_host", "GET /health HTTP/1.1\r\n\r\n", 400, kBad, "Host header"),
      refused("two_hosts", "GET /health HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n", 400, kBad, "more than one Host"),
      refused("bad_method_token", "GE(T /health HTTP/1.1\r\nHost: localhost\r\n\r\n", 400, kBad, "request method"),
      // Chunked bodies
      refused("chunk_size_not_hex", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "zz\r\n{}\r\n0\r\n\r\n"), 400, kBad, "chunk size"),
      refused("chunk_size_17_digits", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "00000000000000002\r\n{}\r\n0\r\n\r\n"), 400, kBad, "chunk size"),
      refused("chunk_size_negative", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "-2\r\n{}\r\n0\r\n\r\n"), 400, kBad, "chunk size"),
      refused("chunk_data_without_crlf", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "2\r\n{}XX0\r\n\r\n"), 400, kBad, "CRLF"),
      refused("chunk_declares_4_gib", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "FFFFFFFF\r\n{}"), 413, kLarge, "server.body_limit_bytes"),
      refused("chunk_extension_flood", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "2;" + std::string(4000, 'e') + "\r\n{}\r\n0\r\n\r\n"), 400, kBad, "chunk size line too long"),
      refused("chunk_trailer_flood", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "2\r\n{}\r\n0\r\n" + many_headers(kHeaderCount + 1) + "\r\n"), 431, kHeaders, "server.max_header_count"),
      {"chunked_64_mib_bomb",
       [] {
         return repeated(post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", ""),
                         "10000\r\n" + std::string(0x10000, ' ') + "\r\n", 1024, "0\r\n\r\n");
       },
       // The limit in force, not what was left of it when the chunk came.
       413, kLarge, "limit of " + std::to_string(kBodyLimit) + " bytes (server.body_limit_bytes)"},
      // Content-Encoding
      refused("encoding_br", post_count("Content-Type: application/json\r\nContent-Encoding: br\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "'br'"),
      refused("encoding_compress", post_count("Content-Type: application/json\r\nContent-Encoding: compress\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "'compress'"),
      refused("encoding_deflate", post_count("Content-Type: application/json\r\nContent-Encoding: deflate\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "'deflate'"),
      refused("encoding_garbage", post_count("Content-Type: application/json\r\nContent-Encoding: x%$#\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "not supported"),
      refused("encoding_gzip_twice", post_count("Content-Type: application/json\r\nContent-Encoding: gzip, gzip\r\nContent-Length: " + std::to_string(gzip_ok.size()) + "\r\n", gzip_ok), 415, kMedia, "one gzip layer"),
      refused("encoding_gzip_and_br_headers", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Encoding: br\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "'br'"),
      refused("gzip_corrupt", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Length: 10\r\n", "not gzip!!"), 400, kBad, "gzip body is corrupt"),
      refused("gzip_truncated", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Length: " + std::to_string(gzip_ok.size() - 6) + "\r\n", gzip_ok.substr(0, gzip_ok.size() - 6)), 400, kBad, "truncated"),
      refused("gzip_trailing_bytes", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Length: " + std::to_string(gzip_ok.size() + 4) + "\r\n", gzip_ok + "JUNK"), 400, kBad, "after the end of the gzip body"),
      refused("gzip_bomb_300_mib", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Length: " + std::to_string(bomb.size()) + "\r\n", bomb), 413, kLarge, "server.body_limit_bytes"),
      refused("gzip_bomb_chunked", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nTransfer-Encoding: chunked\r\n", chunked(bomb)), 413, kLarge, "server.body_limit_bytes"),
      // Content types
      refused("form_encoded", post_count("Content-Type: application/x-www-form-urlencoded\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "application/json"),
      refused("form_encoded_over_8_kb", post_count("Content-Type: application/x-www-form-urlencoded\r\nContent-Length: " + std::to_string(form_9k.size()) + "\r\n", form_9k), 415, kMedia, "application/json"),
      refused("text_plain", post_count("Content-Type: text/plain\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "text/plain"),
      refused("multipart", post_count("Content-Type: multipart/form-data; boundary=x\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "multipart"),
      refused("no_content_type", post_count("Content-Length: 2\r\n", "{}"), 415, kMedia, "application/json"),
      refused("json_lookalike", post_count("Content-Type: application/jsonx\r\nContent-Length: 2\r\n", "{}"), 415, kMedia, "application/jsonx"),
      refused("chunked_form", post_count("Content-Type: application/x-www-form-urlencoded\r\nTransfer-Encoding: chunked\r\n", chunked("{}")), 415, kMedia, "application/json"),
      refused("two_content_types", post_count("Content-Type: application/json\r\nContent-Type: text/plain\r\nContent-Length: 2\r\n", "{}"), 400, kBad, "more than one Content-Type"),
      // Header floods
      refused("header_count_over_limit", "GET /health HTTP/1.1\r\nHost: localhost\r\n" + many_headers(kHeaderCount) + "\r\n", 431, kHeaders, "server.max_header_count"),
      {"header_flood_300000",
       [] { return repeated("GET /health HTTP/1.1\r\nHost: localhost\r\n", "X-Flood: 1\r\n", 300000, "\r\n"); },
       431, kHeaders, "server.max_header_count"},
      refused("huge_header_line", "GET /health HTTP/1.1\r\nHost: localhost\r\nX-Big: " + std::string(100000, 'a') + "\r\n\r\n", 431, kHeaders, "server.max_header_bytes"),
      refused("header_bytes_over_budget", "GET /health HTTP/1.1\r\nHost: localhost\r\nX-A: " + std::string(kHeaderBytes / 2, 'a') + "\r\nX-B: " + std::string(kHeaderBytes / 2, 'b') + "\r\n\r\n", 431, kHeaders, "server.max_header_bytes"),
      refused("huge_request_line", "GET /" + std::string(100000, 'p') + " HTTP/1.1\r\nHost: localhost\r\n\r\n", 431, kHeaders, "server.max_header_bytes"),
      {"empty_lines_flood", [] { return repeated("", "\r\n", 10000, "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n"); },
       431, kHeaders, "server.max_header_bytes"},
      // Slow clients: the deadline covers the whole request, not each read
      {"slowloris_head", [] { return bytes("GET /health HTTP/1.1\r\nHost: localhost\r\nX-Slow: abc\r\n\r\n"); },
       400, kBad, "server.read_timeout_s", {std::chrono::milliseconds(150), 16}},
      {"slowloris_body", [slow_post] { return bytes(slow_post); }, 400, kBad, "server.read_timeout_s",
       {std::chrono::milliseconds(150), slow_post.size() - slow_body.size() + 3}},
      // Paths: decoded control bytes reach the router (and are escaped in the log)
      answered("percent_newline_in_path", "GET /v2/a%0Ab HTTP/1.1\r\nHost: localhost\r\n\r\n", 404),
      answered("percent_nul_in_path", "GET /v1/scenes/a%00b HTTP/1.1\r\nHost: localhost\r\n\r\n", 404),
      answered("percent_crlf_forged_request", "GET /v2/x%0D%0AGET%20/health HTTP/1.1\r\nHost: localhost\r\n\r\n", 404),
      answered("dot_dot_path", "GET /../../etc/passwd HTTP/1.1\r\nHost: localhost\r\n\r\n", 404),
      // Requests that must be served
      answered("post_without_body_is_empty", post_count("", ""), 200),
      answered("post_length_zero", post_count("Content-Length: 0\r\n", ""), 200),
      answered("json_with_charset", post_count("Content-Type: application/json; charset=utf-8\r\nContent-Length: 2\r\n", "{}"), 200),
      answered("plus_json_type", post_count("Content-Type: application/merge-patch+json\r\nContent-Length: 2\r\n", "{}"), 200),
      answered("chunked_upper_case_coding", post_count("Content-Type: application/json\r\nTransfer-Encoding: CHUNKED\r\n", chunked("{}")), 200),
      answered("chunked_with_trailer", post_count("Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n", "2;ext=1\r\n{}\r\n0\r\nX-T: 1\r\n\r\n"), 200),
      answered("gzip_body", post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\nContent-Length: " + std::to_string(gzip_ok.size()) + "\r\n", gzip_ok), 200),
      answered("gzip_chunked_body", post_count("Content-Type: application/json\r\nContent-Encoding: GZIP\r\nTransfer-Encoding: chunked\r\n", chunked(gzip_ok)), 200),
      answered("identity_encoding", post_count("Content-Type: application/json\r\nContent-Encoding: identity\r\nContent-Length: 2\r\n", "{}"), 200),
      answered("pipelined_pair", "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\nGET /health HTTP/1.1\r\nHost: localhost\r\n\r\n", 200, 2),
      answered("leading_empty_line", "\r\nGET /health HTTP/1.1\r\nHost: localhost\r\n\r\n", 200),
  };
  return c;
}

class HttpIntake : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("http-intake"));
    fs::create_directories(*dir_ / "scenes");
    write_scene_folder(*dir_ / "scenes");
    write_config(*dir_ / "graft.json",
                 {{"server",
                   {{"body_limit_bytes", kBodyLimit},
                    {"max_header_count", kHeaderCount},
                    {"max_header_bytes", kHeaderBytes},
                    {"read_timeout_s", 1},
                    {"threads", 4}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(),
                                 "--scenes", (*dir_ / "scenes").string(), "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static fs::path* dir_;
  static ServerProcess* server_;
};

fs::path* HttpIntake::dir_ = nullptr;
ServerProcess* HttpIntake::server_ = nullptr;

TEST_F(HttpIntake, HostileInputsGetTheirStatusAndTheServerKeepsServing) {
  const std::vector<Case> table = cases();
  ASSERT_GE(table.size(), 50u);
  for (const Case& c : table) {
    SCOPED_TRACE(c.name);
    const Exchange ex = exchange(server_->port(), c.request(), c.responses, !c.type.empty(), c.pace);
    ASSERT_EQ(ex.responses.size(), c.responses) << "rest: " << ex.rest.substr(0, 200);
    const RawResponse& r = ex.responses.front();
    EXPECT_EQ(r.status, c.status) << r.body;
    EXPECT_EQ(r.headers.count("content-type") ? r.headers.at("content-type") : "", "application/json");
    const json body = json::parse(r.body, nullptr, false);
    if (!c.type.empty()) {
      ASSERT_TRUE(body.is_object() && body.contains("error")) << r.body;
      EXPECT_EQ(body["error"].value("code", 0), c.status) << r.body;
      EXPECT_EQ(body["error"].value("type", ""), c.type) << r.body;
      EXPECT_NE(body["error"].value("message", "").find(c.needle), std::string::npos)
          << "message should mention '" << c.needle << "': " << r.body;
      // Refused: the connection is closed after exactly one response.
      EXPECT_EQ(r.headers.count("connection") ? r.headers.at("connection") : "", "close");
      EXPECT_TRUE(ex.closed_by_server);
      EXPECT_TRUE(ex.rest.empty()) << "bytes after the refusal: " << ex.rest.substr(0, 200);
    } else {
      EXPECT_TRUE(body.is_object()) << r.body;
      for (const RawResponse& more : ex.responses) EXPECT_EQ(more.status, c.status) << more.body;
    }
    httplib::Client client("127.0.0.1", server_->port());
    const Reply health = get(client, "/health");
    EXPECT_EQ(health.status, 200) << "after " << c.name << ": " << server_->log().substr(0, 2000);
  }
  // No smuggled request was ever routed.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the log is written every 100 ms
  EXPECT_EQ(server_->log().find("/v2/smuggled"), std::string::npos);
}

TEST_F(HttpIntake, ExpectContinueGetsContinueThenTheAnswer) {
  const std::string body = "{\"class\": \"chair\"}";
  const Exchange ex = exchange(
      server_->port(),
      bytes(post_count("Content-Type: application/json\r\nExpect: 100-continue\r\nContent-Length: " +
                           std::to_string(body.size()) + "\r\n",
                       body)),
      1);
  EXPECT_TRUE(ex.continued);
  ASSERT_EQ(ex.responses.size(), 1u);
  EXPECT_EQ(ex.responses[0].status, 200) << ex.responses[0].body;
  EXPECT_EQ(json::parse(ex.responses[0].body)["result"]["classes"].size(), 1u);
}

TEST_F(HttpIntake, GzipBodyIsDecodedBeforeTheRoute) {
  const std::string plain = "{\"class\": \"chair\"}";
  const std::string zipped = gzip(plain);
  const auto reply = [&](const std::string& request) {
    const Exchange ex = exchange(server_->port(), bytes(request), 1);
    return ex.responses.empty() ? json() : json::parse(ex.responses[0].body, nullptr, false);
  };
  const json direct = reply(json_post(plain));
  const json decoded = reply(post_count("Content-Type: application/json\r\nContent-Encoding: gzip\r\n"
                                        "Content-Length: " + std::to_string(zipped.size()) + "\r\n",
                                        zipped));
  ASSERT_EQ(direct["result"]["classes"].size(), 1u) << direct;
  EXPECT_EQ(decoded, direct);
}

// The client's keep-alive connection serves many requests: the loop keeps it.
TEST_F(HttpIntake, KeepAliveServesRequestsInTurn) {
  const int sock = connect_to(server_->port());
  ASSERT_GE(sock, 0);
  std::string raw;
  Exchange ex;
  for (int i = 0; i < 20; ++i) {
    const std::string request = json_post("{}");
    ASSERT_EQ(send(sock, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
    char buffer[65536];
    while (ex.responses.size() < static_cast<std::size_t>(i + 1)) {
      pollfd p{sock, POLLIN, 0};
      ASSERT_GT(poll(&p, 1, 10000), 0);
      const ssize_t n = recv(sock, buffer, sizeof buffer, 0);
      ASSERT_GT(n, 0) << "closed after " << i << " requests";
      raw.append(buffer, static_cast<std::size_t>(n));
      parse_responses(raw, ex);
    }
    EXPECT_EQ(ex.responses.back().status, 200);
    EXPECT_EQ(ex.responses.back().headers.count("connection"), 0u);
  }
  close(sock);
}

// A percent-encoded line break is escaped in the access log, not written out.
TEST_F(HttpIntake, AccessLogEscapesControlBytes) {
  const Exchange ex = exchange(
      server_->port(),
      bytes("GET /v2/x%0A2000-01-01T00:00:00Z%20GET%20/forged%20200%200.001ms HTTP/1.1\r\nHost: localhost\r\n\r\n"), 1);
  ASSERT_EQ(ex.responses.size(), 1u);
  EXPECT_EQ(ex.responses[0].status, 404);
  std::string log;
  for (int i = 0; i < 300 && log.find("/forged") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    log = server_->log();
  }
  EXPECT_NE(log.find("GET /v2/x\\x0a2000-01-01T00:00:00Z\\x20GET\\x20/forged"), std::string::npos) << log;
  EXPECT_EQ(log.find("\n2000-01-01T00:00:00Z"), std::string::npos) << log;
}

// Shutting down closes idle keep-alive connections at once instead of
// waiting out their keep-alive timeout (here far longer than the bound).
TEST(HttpIntakeShutdown, IdleKeepAliveConnectionsDoNotDelayTheExit) {
  const fs::path dir = make_temp_dir("http-intake-shutdown");
  fs::create_directories(dir / "scenes");
  write_scene_folder(dir / "scenes");
  write_config(dir / "graft.json", {{"server", {{"keep_alive_timeout_s", 600}, {"threads", 4}}}});
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
                        (dir / "scenes").string(), "--port", "0"},
                       dir / "server.log");
  std::vector<int> idle;
  for (int i = 0; i < 4; ++i) {
    const int sock = connect_to(server.port());
    ASSERT_GE(sock, 0);
    const std::string request = "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n";
    ASSERT_EQ(send(sock, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
    char buffer[4096];
    pollfd p{sock, POLLIN, 0};
    ASSERT_GT(poll(&p, 1, 10000), 0);
    ASSERT_GT(recv(sock, buffer, sizeof buffer, 0), 0);  // answered; the connection stays open
    idle.push_back(sock);
  }
  EXPECT_EQ(server.stop(SIGTERM, 30), 0) << server.log();
  for (int sock : idle) close(sock);
}

}  // namespace
}  // namespace graft::testing
