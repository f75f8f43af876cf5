#include "http_post.h"

#include <curl/curl.h>

#include <algorithm>
#include <cctype>
#include <ctime>
#include <memory>
#include <mutex>

#include "common/text.h"

namespace graft::model::detail {
namespace {

// curl_global_init is not thread-safe, so it runs exactly once per process.
void init_curl_once() {
  static std::once_flag once;
  std::call_once(once, [] { curl_global_init(CURL_GLOBAL_DEFAULT); });
}

struct Sink {
  std::string body;
  size_t max_bytes = 0;
  bool overflow = false;
  size_t header_bytes = 0;
  bool headers_overflow = false;
  std::optional<long> retry_after_ms;      // from Retry-After
  std::optional<long> retry_after_ms_hdr;  // from retry-after-ms, which wins
};

size_t on_body(char* data, size_t size, size_t count, void* user) {
  auto* sink = static_cast<Sink*>(user);
  const size_t n = size * count;
  if (sink->body.size() + n > sink->max_bytes) {
    sink->overflow = true;
    return 0;  // makes libcurl abort the transfer
  }
  sink->body.append(data, n);
  return n;
}

// Leading decimal digits as a saturating count; nothing when there are none.
std::optional<long> saturating_digits(const std::string& digits, size_t& used, long max) {
  used = 0;
  long value = 0;
  while (used < digits.size() && digits[used] >= '0' && digits[used] <= '9') {
    const int d = digits[used++] - '0';
    value = value > (max - d) / 10 ? max : value * 10 + d;
  }
  if (used == 0) return std::nullopt;
  return value;
}

// Retry-After in ms from now (RFC 9110: whole seconds, or an HTTP-date).
// Huge values saturate, dates in the past are 0, anything else (negative,
// fractional, garbage) is absent: a header never overflows the wait.
std::optional<long> parse_retry_after(const std::string& raw) {
  const std::string value(text::trim(raw, text::kLineSpace));
  if (value.empty()) return std::nullopt;
  size_t used = 0;
  if (const auto seconds = saturating_digits(value, used, kMaxRetryAfterMs / 1000)) {
    if (used != value.size()) return std::nullopt;
    return *seconds * 1000;
  }
  const time_t when = curl_getdate(value.c_str(), nullptr);
  if (when == -1) return std::nullopt;
  const time_t now = std::time(nullptr);
  if (when <= now) return 0;
  const long max_seconds = kMaxRetryAfterMs / 1000;
  return when - now > max_seconds ? kMaxRetryAfterMs : static_cast<long>(when - now) * 1000;
}

// retry-after-ms (as OpenAI's API and SDKs send it): milliseconds, possibly
// with a fraction, which is dropped. Garbage is absent, as for Retry-After.
std::optional<long> parse_retry_after_ms(const std::string& raw) {
  const std::string value(text::trim(raw, text::kLineSpace));
  size_t used = 0;
  const auto ms = saturating_digits(value, used, kMaxRetryAfterMs);
  if (!ms) return std::nullopt;
  if (used < value.size()) {
    if (value[used] != '.') return std::nullopt;
    for (size_t i = used + 1; i < value.size(); ++i) {
      if (value[i] < '0' || value[i] > '9') return std::nullopt;
    }
  }
  return ms;
}

size_t on_header(char* data, size_t size, size_t count, void* user) {
  auto* sink = static_cast<Sink*>(user);
  const size_t n = size * count;
  sink->header_bytes += n;
  if (sink->header_bytes > kMaxReplyHeaderBytes) {
    sink->headers_overflow = true;
    return 0;  // stops the transfer
  }
  std::string line(data, n);
  const auto colon = line.find(':');
  if (colon != std::string::npos) {
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (name == "retry-after") sink->retry_after_ms = parse_retry_after(line.substr(colon + 1));
    if (name == "retry-after-ms") sink->retry_after_ms_hdr = parse_retry_after_ms(line.substr(colon + 1));
  }
  return n;
}

Transport classify(CURLcode code) {
  switch (code) {
    case CURLE_OK: return Transport::Ok;
    case CURLE_COULDNT_CONNECT: return Transport::Refused;
    case CURLE_COULDNT_RESOLVE_HOST:
    case CURLE_COULDNT_RESOLVE_PROXY: return Transport::Unreachable;
    case CURLE_OPERATION_TIMEDOUT: return Transport::TimedOut;
    case CURLE_GOT_NOTHING:
    case CURLE_PARTIAL_FILE:
    case CURLE_RECV_ERROR:
    case CURLE_SEND_ERROR: return Transport::Dropped;
    default: return Transport::Failed;
  }
}

// A handle for one request, from the pool when there is one, back to it after.
class Lease {
 public:
  explicit Lease(ConnectionPool* pool)
      : pool_(pool), handle_(pool ? static_cast<CURL*>(pool->take()) : curl_easy_init()) {
    // Options of the last request go; its open connection stays.
    if (pool_ && handle_) curl_easy_reset(handle_);
  }
  ~Lease() {
    if (!handle_) return;
    if (pool_) {
      pool_->give_back(handle_);
    } else {
      curl_easy_cleanup(handle_);
    }
  }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  CURL* get() const { return handle_; }

 private:
  ConnectionPool* pool_;
  CURL* handle_;
};

// body: the JSON to POST, or nothing for a GET.
HttpResult perform(ConnectionPool* pool, const std::string& url, const std::string* body,
                   const std::vector<std::string>& headers, const PostOptions& options) {
  init_curl_once();
  HttpResult result;
  const Lease curl(pool);
  if (!curl.get()) {
    result.curl_error = "curl_easy_init failed";
    return result;
  }
  curl_slist* list = nullptr;
  for (const auto& h : headers) list = curl_slist_append(list, h.c_str());
  std::unique_ptr<curl_slist, decltype(&curl_slist_free_all)> header_list(list,
                                                                          curl_slist_free_all);
  Sink sink;
  sink.max_bytes = options.max_reply_bytes;
  char error_buffer[CURL_ERROR_SIZE] = {0};

  CURL* h = curl.get();
  curl_easy_setopt(h, CURLOPT_URL, url.c_str());
  if (body) {
    curl_easy_setopt(h, CURLOPT_POST, 1L);
    curl_easy_setopt(h, CURLOPT_POSTFIELDS, body->data());
    curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE_LARGE, static_cast<curl_off_t>(body->size()));
  }
  curl_easy_setopt(h, CURLOPT_HTTPHEADER, header_list.get());
  curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT_MS, options.connect_timeout_ms);
  curl_easy_setopt(h, CURLOPT_TIMEOUT_MS, options.total_timeout_ms);
  // Server worker threads call this: no signals (SIGALRM for DNS timeouts).
  curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);
  curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, on_body);
  curl_easy_setopt(h, CURLOPT_WRITEDATA, &sink);
  curl_easy_setopt(h, CURLOPT_HEADERFUNCTION, on_header);
  curl_easy_setopt(h, CURLOPT_HEADERDATA, &sink);
  curl_easy_setopt(h, CURLOPT_ERRORBUFFER, error_buffer);
  curl_easy_setopt(h, CURLOPT_PROTOCOLS_STR, "http,https");
  curl_easy_setopt(h, CURLOPT_ACCEPT_ENCODING, "");  // whatever this libcurl decodes

  const CURLcode code = curl_easy_perform(h);
  if (code == CURLE_WRITE_ERROR && sink.overflow) {
    result.transport = Transport::TooLarge;
  } else if ((code == CURLE_WRITE_ERROR && sink.headers_overflow) || code == CURLE_OUT_OF_MEMORY) {
    // libcurl reports a header over its own cap as running out of memory.
    result.transport = Transport::HeadersTooLarge;
  } else {
    result.transport = classify(code);
  }
  if (code != CURLE_OK) {
    result.curl_error = error_buffer[0] ? error_buffer : curl_easy_strerror(code);
    return result;
  }
  curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &result.status);
  result.body = std::move(sink.body);
  result.retry_after_ms = sink.retry_after_ms_hdr ? sink.retry_after_ms_hdr : sink.retry_after_ms;
  return result;
}

}  // namespace

ConnectionPool::~ConnectionPool() {
  for (void* handle : idle_) curl_easy_cleanup(static_cast<CURL*>(handle));
}

void* ConnectionPool::take() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!idle_.empty()) {
      void* handle = idle_.back();
      idle_.pop_back();
      return handle;
    }
  }
  init_curl_once();
  return curl_easy_init();
}

void ConnectionPool::give_back(void* handle) {
  std::lock_guard<std::mutex> lock(mutex_);
  idle_.push_back(handle);
}

HttpResult http_post_json(ConnectionPool* pool, const std::string& url, const std::string& body,
                          const std::vector<std::string>& headers, const PostOptions& options) {
  return perform(pool, url, &body, headers, options);
}

HttpResult http_get(ConnectionPool* pool, const std::string& url, const std::vector<std::string>& headers,
                    const PostOptions& options) {
  return perform(pool, url, nullptr, headers, options);
}

}  // namespace graft::model::detail
