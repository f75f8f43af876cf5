#include "model/chat_client.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <thread>

#include <curl/curl.h>

#include "common/error.h"
#include "dialect_wire.h"
#include "http_post.h"
#include "wire_format.h"

namespace graft::model {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

void require(bool ok, const std::string& field, const std::string& problem) {
  if (!ok) throw Error(ErrorKind::BadArgument, "model." + field + " " + problem);
}

long ms_until(Clock::time_point t) {
  return static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count());
}

// What one attempt ended with, when it did not yield a reply.
struct Failure {
  ErrorKind kind;
  std::string message;
  bool retryable;
  long upstream_status = 0;
  std::optional<long> retry_after_ms;
  detail::UpstreamError upstream;  // what an error body said, when one came
};

Failure judge_transport(const detail::HttpResult& r, const std::string& endpoint) {
  using detail::Transport;
  const std::string who = "model endpoint " + endpoint;
  Failure f{ErrorKind::Upstream, "request to " + who + " failed: " + r.curl_error, false, 0, {}, {}};
  switch (r.transport) {
    case Transport::Refused:
      // Nothing listens there now: a server restarting or being rolled over
      // listens again soon, so this is retried until the deadline.
      f.message = who + " is unreachable (connection refused): " + r.curl_error;
      f.retryable = true;
      break;
    case Transport::Unreachable:
      // No such host or route: retrying within one request would only hold the worker.
      f.message = who + " is unreachable: " + r.curl_error;
      break;
    case Transport::TimedOut:
      f = {ErrorKind::UpstreamTimeout, who + " did not answer in time: " + r.curl_error, true, 0, {}, {}};
      break;
    case Transport::Dropped:
      f.message = who + " closed the connection without a complete reply: " + r.curl_error;
      f.retryable = true;
      break;
    case Transport::TooLarge:
      f.message = who + " sent a reply over model.max_reply_bytes";
      break;
    case Transport::HeadersTooLarge:
      f.message = who + " sent reply headers over the limit of " + std::to_string(detail::kMaxReplyHeaderBytes) +
                  " bytes in all (" + std::to_string(CURL_MAX_HTTP_HEADER) + " for one header)";
      break;
    case Transport::Failed:
    case Transport::Ok:
      break;
  }
  return f;
}

Failure judge_status(const detail::HttpResult& r, const std::string& endpoint) {
  const bool retryable = r.status == 429 || r.status >= 500;
  detail::UpstreamError upstream = detail::upstream_error(r.body);
  return {ErrorKind::Upstream,
          "model endpoint " + endpoint + " answered HTTP " + std::to_string(r.status) + ": " +
              upstream.message,
          retryable, r.status, r.retry_after_ms, std::move(upstream)};
}

// A server's Retry-After wins when it sent one, whatever its size: the caller
// gives up at once when it does not fit in the deadline (retrying sooner than
// asked only earns another 429). Otherwise exponential backoff with equal
// jitter, capped at backoff_max_s, so many workers retrying at once spread out.
long backoff_ms(long base_ms, long cap, int attempt, const std::optional<long>& retry_after_ms) {
  if (retry_after_ms) return std::clamp(*retry_after_ms, 0L, detail::kMaxRetryAfterMs);
  long full = std::min(cap, base_ms);
  for (int doubling = 1; doubling < attempt && full < cap; ++doubling) full = full > cap / 2 ? cap : 2 * full;
  thread_local std::mt19937 rng{std::random_device{}()};
  return full / 2 + std::uniform_int_distribution<long>(0, full - full / 2)(rng);
}

}  // namespace

ChatClient::ChatClient(ClientConfig config)
    : config_(std::move(config)), dialect_(&dialect_named(config_.dialect)),
      pool_(config_.reuse_connections ? std::make_unique<detail::ConnectionPool>() : nullptr) {
  const std::string& url = config_.base_url;
  require(url.rfind("http://", 0) == 0 || url.rfind("https://", 0) == 0, "base_url",
          "must start with http:// or https://, got '" + url + "'");
  require(!config_.model.empty(), "model", "must not be empty");
  require(config_.connect_timeout_s > 0, "connect_timeout_s", "must be positive");
  require(config_.attempt_timeout_s > 0, "attempt_timeout_s", "must be positive");
  require(config_.timeout_s > 0, "timeout_s", "must be positive");
  require(config_.retries >= 0, "retries", "must not be negative");
  require(config_.backoff_base_s >= 0, "backoff_base_s", "must not be negative");
  require(config_.backoff_max_s >= 0, "backoff_max_s", "must not be negative");
  deadline_ms_ = static_cast<long>(config_.timeout_s * 1000);
  // Shorter attempts than the deadline leave room for the retry after a timeout.
  attempt_ms_ = std::max(1L, static_cast<long>(config_.attempt_timeout_s * 1000));
  connect_ms_ = std::max(1L, static_cast<long>(config_.connect_timeout_s * 1000));
  backoff_base_ms_ = static_cast<long>(config_.backoff_base_s * 1000);
  backoff_max_ms_ = static_cast<long>(config_.backoff_max_s * 1000);
  require(config_.max_images >= 0, "max_images", "must not be negative");
  require(config_.max_reply_bytes > 0, "max_reply_bytes", "must be positive");
  require(config_.context_tokens >= 0, "context_tokens", "must not be negative");
  base_url_ = url;
  while (!base_url_.empty() && base_url_.back() == '/') base_url_.pop_back();
  endpoint_ = dialect_->ollama_native_api ? detail::ollama_chat_endpoint(base_url_) : base_url_ + "/chat/completions";
  if (!config_.api_key_env.empty()) {
    const char* key = std::getenv(config_.api_key_env.c_str());
    require(key != nullptr && *key != '\0', "api_key_env",
            "names the environment variable '" + config_.api_key_env + "', which is not set");
    api_key_ = key;
  }
}

ChatClient::~ChatClient() = default;

bool ChatClient::tools_by_prompt() const {
  return !config_.tool_calls || dialect_->tool_routing == ToolRouting::Prompt || tools_refused_.load();
}

json ChatClient::request_body(const ChatRequest& request) const { return body_for(request, tools_by_prompt()); }

json ChatClient::body_for(const ChatRequest& request, bool by_prompt) const {
  json messages = json::array();
  if (!request.system.empty()) messages.push_back({{"role", "system"}, {"content", request.system}});
  if (!request.history.is_array()) {
    throw Error(ErrorKind::BadArgument, "chat request history must be an array of messages");
  }
  for (const json& message : request.history) messages.push_back(message);
  if (!request.user.empty()) messages.push_back(user_message(request.user));
  if (messages.empty()) throw Error(ErrorKind::BadArgument, "chat request has no messages");

  const int images = detail::count_images(messages);
  if (images > config_.max_images) {
    throw Error(ErrorKind::BadArgument,
                "chat request carries " + std::to_string(images) + " images, more than model.max_images = " +
                    std::to_string(config_.max_images),
                {{"images", images}, {"max_images", config_.max_images}});
  }

  if (!request.tools.is_null() && !request.tools.is_array()) {
    throw Error(ErrorKind::BadArgument, "chat request tools must be an array");
  }
  if (by_prompt) messages = detail::prompt_routing_messages(messages, request.tools);
  json body = {{"model", config_.model}, {"messages", std::move(messages)}, {"stream", false}};
  if (!by_prompt && !request.tools.is_null()) body["tools"] = request.tools;
  if (!by_prompt && !request.tool_choice.is_null()) body["tool_choice"] = request.tool_choice;
  if (request.temperature && dialect_->sends_temperature) body["temperature"] = *request.temperature;
  if (request.max_tokens) body[dialect_->token_limit_field] = *request.max_tokens;
  if (dialect_->ollama_native_api) {
    return detail::ollama_chat_request(body, dialect_->token_limit_field, config_.context_tokens);
  }
  return body;
}

ChatReply ChatClient::read_reply(const std::string& body, const ChatRequest& request, bool by_prompt) const {
  ChatReply reply;
  const json parsed = detail::parse_body(body, endpoint_, config_.reply_limits);
  detail::read_completion(dialect_->ollama_native_api ? detail::completion_from_ollama(parsed, endpoint_) : parsed,
                          endpoint_, *dialect_, reply, config_.reply_limits);
  reply.tools_by_prompt = by_prompt && !request.tools.is_null();
  // Read a call from the text in native mode too: a server whose tool parser
  // is off, or a template that dropped the tools, leaves the model writing it.
  if (!request.tools.is_null() && reply.tool_calls.empty()) {
    if (auto call = detail::tool_call_in_text(reply.text, request.tools, config_.reply_limits)) {
      reply.tool_calls.push_back(std::move(*call));
      reply.text.clear();
    }
  }
  if (reply.finish_reason != "length") return reply;
  // Cut off at the token limit: with nothing left to read (a thinking model
  // that spent it all thinking) the caller would see an empty answer and no cause.
  const bool nothing = reply.text.empty() && reply.tool_calls.empty();
  if (!nothing && dialect_->cut_off == CutOffReply::ErrorWhenEmpty) return reply;
  const std::string limit = request.max_tokens ? std::to_string(*request.max_tokens) : std::string("unset");
  const std::string where = !nothing                  ? "mid-answer"
                            : reply.reasoning.empty() ? "before it answered"
                                                      : "while it was still thinking, before it answered";
  Details details = {{"endpoint", endpoint_}, {"finish_reason", "length"}, {"reasoning_chars", reply.reasoning.size()}};
  if (request.max_tokens) details.set("max_tokens", *request.max_tokens);
  if (reply.completion_tokens) details.set("completion_tokens", *reply.completion_tokens);
  throw Error(ErrorKind::Upstream,
              "the model's reply from " + endpoint_ + " was cut off at its token limit (finish_reason \"length\") " +
                  where + "; raise model.max_tokens (now " + limit + ")",
              std::move(details));
}

std::vector<std::string> ChatClient::headers() const {
  std::vector<std::string> headers = {"Content-Type: application/json",
                                      "Accept: application/json",
                                      // Image bodies exceed 1 KiB; libcurl would wait for a
                                      // 100-continue that many servers never send.
                                      "Expect:"};
  if (!api_key_.empty()) headers.push_back("Authorization: Bearer " + api_key_);
  return headers;
}

std::vector<std::string> ChatClient::list_models(long timeout_ms) const {
  const std::string url = base_url_ + "/models";
  detail::PostOptions options;
  options.total_timeout_ms = std::max(1L, timeout_ms);
  options.connect_timeout_ms = std::min(connect_ms_, options.total_timeout_ms);
  options.max_reply_bytes = config_.max_reply_bytes;
  const detail::HttpResult result = detail::http_get(pool_.get(), url, headers(), options);
  if (result.transport != detail::Transport::Ok) {
    const Failure f = judge_transport(result, url);
    throw Error(f.kind, f.message, {{"endpoint", url}});
  }
  if (result.status < 200 || result.status >= 300) {
    const Failure f = judge_status(result, url);
    throw Error(f.kind, f.message, {{"endpoint", url}, {"upstream_status", result.status}});
  }
  std::vector<std::string> ids;
  try {
    const json document = json_input::parse(result.body, config_.reply_limits);
    const json_input::Reader list(document);  // a view: the document must outlive it
    const json_input::Reader data = list.field("data");
    for (size_t i = 0; i < data.size(); ++i) ids.push_back(data.at(i).field("id").string());
  } catch (const json_input::InputError& e) {
    throw Error(ErrorKind::Upstream, "malformed model list from " + url + ": " + e.what(),
                {{"endpoint", url}});
  }
  return ids;
}

ChatReply ChatClient::complete(const ChatRequest& request) const {
  bool by_prompt = tools_by_prompt();
  std::string body = body_for(request, by_prompt).dump();
  // Whether a refusal could be about tools: the request offers some, or
  // carries the calls of an earlier turn.
  bool carries_tools = !by_prompt && (!request.tools.is_null() || body.find("\"tool_calls\"") != std::string::npos);
  std::vector<std::string> headers = this->headers();
  // Only visible ASCII: a line break would let the id write headers of its own.
  const bool visible = std::all_of(request.request_id.begin(), request.request_id.end(),
                                   [](unsigned char c) { return c > 0x20 && c < 0x7f; });
  if (!request.request_id.empty() && visible) headers.push_back("X-Request-Id: " + request.request_id);

  const auto start = Clock::now();
  const long deadline_ms = std::max(1L, std::min(deadline_ms_, request.deadline_ms.value_or(deadline_ms_)));
  const auto deadline = start + std::chrono::milliseconds(deadline_ms);
  std::optional<Failure> last;
  std::vector<long> waits;
  int attempt = 0;
  int retries = 0;  // of failures other than a refused connection, which only the deadline bounds
  for (;;) {
    ++attempt;
    // At least 1 ms: libcurl reads a timeout of 0 as "wait forever".
    const long remaining = std::max(1L, ms_until(deadline));
    detail::PostOptions options;
    options.total_timeout_ms = std::min(attempt_ms_, remaining);
    options.connect_timeout_ms = std::min(connect_ms_, options.total_timeout_ms);
    options.max_reply_bytes = config_.max_reply_bytes;
    const detail::HttpResult result = detail::http_post_json(pool_.get(), endpoint_, body, headers, options);

    if (result.transport == detail::Transport::Ok && result.status >= 200 && result.status < 300) {
      ChatReply reply = read_reply(result.body, request, by_prompt);
      reply.raw_body = result.body;
      reply.attempts = attempt;
      reply.backoff_ms = std::move(waits);
      reply.latency_ms =
          std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      return reply;
    }
    last = result.transport == detail::Transport::Ok ? judge_status(result, endpoint_)
                                                     : judge_transport(result, endpoint_);
    if (carries_tools && last->upstream_status && detail::refuses_tools(last->upstream_status, last->upstream.message)) {
      // The server or its chat template cannot take tools: ask again at once
      // with them in the prompt, and keep doing so.
      if (!tools_refused_.exchange(true)) {
        std::fprintf(stderr, "graft-server: %s refused tools (%s); routing uses the JSON-in-text prompt from now on\n",
                     endpoint_.c_str(), last->upstream.message.c_str());
      }
      by_prompt = true;
      carries_tools = false;
      body = body_for(request, true).dump();
      continue;
    }
    const bool refused = result.transport == detail::Transport::Refused;
    if (!last->retryable || (!refused && retries >= config_.retries)) break;
    if (!refused) ++retries;
    const long wait = backoff_ms(backoff_base_ms_, backoff_max_ms_, refused ? std::min(attempt, 16) : retries, last->retry_after_ms);
    if (wait >= ms_until(deadline)) {  // sleeping would overrun the deadline: give up now
      if (last->retry_after_ms) {
        last->message += "; its Retry-After of " + std::to_string(*last->retry_after_ms) +
                         " ms leaves no retry within the call's deadline";
      }
      break;
    }
    waits.push_back(wait);
    std::this_thread::sleep_for(std::chrono::milliseconds(wait));
  }

  Details details = {{"endpoint", endpoint_}, {"attempts", attempt}, {"backoff_ms", waits}};
  if (last->upstream_status) {
    details.set("upstream_status", last->upstream_status);
    details.set("upstream_message", last->upstream.message);
    if (!last->upstream.type.empty()) details.set("upstream_type", last->upstream.type);
  }
  if (last->retry_after_ms) details.set("retry_after_ms", *last->retry_after_ms);
  std::string message = last->message;
  if (attempt > 1) message += " (after " + std::to_string(attempt) + " attempts)";
  throw Error(last->kind, message, std::move(details));
}

}  // namespace graft::model
