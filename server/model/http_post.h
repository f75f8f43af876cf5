// One HTTP request over libcurl (a JSON POST, or a GET), reporting transport
// failures as data (not exceptions) so the retry loop can decide what is worth
// another attempt.
#pragma once

#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace graft::model::detail {

enum class Transport {
  Ok,           // an HTTP response arrived (any status)
  Refused,      // nothing listens there (yet): a server restarting or rolling over
  Unreachable,  // no route, DNS failure: the server is not there
  TimedOut,     // connect or total timeout hit
  Dropped,      // the connection closed before a complete response
  TooLarge,     // the reply exceeded the size cap
  HeadersTooLarge,  // the reply's headers exceeded kMaxReplyHeaderBytes (or libcurl's cap per header)
  Failed,       // any other libcurl failure
};

// The reply headers read from a model server, all together; libcurl itself
// refuses any one header over CURL_MAX_HTTP_HEADER (100 KiB).
inline constexpr size_t kMaxReplyHeaderBytes = 64 * 1024;

// Retry-After values saturate at a year: any larger wait means the same
// (longer than any call's deadline), and a year in ms never overflows a long.
constexpr long kMaxRetryAfterMs = 365L * 24 * 3600 * 1000;

struct HttpResult {
  Transport transport = Transport::Failed;
  long status = 0;
  std::string body;
  // The wait the server asked for, in ms from now (0..kMaxRetryAfterMs), when
  // usable: OpenAI's `retry-after-ms` when sent, else RFC 9110 `Retry-After`
  // (seconds or an HTTP-date).
  std::optional<long> retry_after_ms;
  std::string curl_error;             // libcurl's description on failure
};

struct PostOptions {
  long connect_timeout_ms = 0;
  long total_timeout_ms = 0;
  size_t max_reply_bytes = 0;
};

// libcurl handles kept between requests, so each keeps its open connection
// (and TLS session) to the server for the next request: one per request in
// flight at the busiest moment, which the model gate bounds. Thread-safe.
class ConnectionPool {
 public:
  ConnectionPool() = default;
  ConnectionPool(const ConnectionPool&) = delete;
  ConnectionPool& operator=(const ConnectionPool&) = delete;
  ~ConnectionPool();

  void* take();             // an idle handle, or a new one (null when libcurl cannot make one)
  void give_back(void* handle);

 private:
  std::mutex mutex_;
  std::vector<void*> idle_;
};

// `pool` may be null: the request then opens and closes a connection of its own.
HttpResult http_post_json(ConnectionPool* pool, const std::string& url, const std::string& body,
                          const std::vector<std::string>& headers, const PostOptions& options);
HttpResult http_get(ConnectionPool* pool, const std::string& url, const std::vector<std::string>& headers,
                    const PostOptions& options);

}  // namespace graft::model::detail
