// Client for OpenAI-compatible chat-completions servers (OpenAI, vLLM,
// llama.cpp, Ollama) over libcurl, in the dialect the server speaks
// (dialect.h). Connections are kept open between calls.
//
// Every failure is a graft::Error: the endpoint unreachable or dropping the
// connection -> Upstream (502), no answer in time -> UpstreamTimeout (504),
// an upstream error status or a reply that is not a chat completion ->
// Upstream with the upstream's own message, a reply cut off at the token
// limit with nothing to read -> Upstream naming model.max_tokens, a request
// that breaks our limits -> BadArgument (400) before anything is sent. A
// refused connection (a server restarting) is retried until the deadline. A
// call never takes longer than ClientConfig::timeout_s, retries included.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/json_input.h"
#include "model/dialect.h"

namespace graft::model {

namespace detail {
class ConnectionPool;
}

struct ClientConfig {
  std::string base_url = "http://127.0.0.1:8000/v1";  // POSTs to <base_url>/chat/completions
  std::string model;
  // NAME of the environment variable holding the API key (the key itself is
  // never stored in config files or written to logs). Empty: no Authorization.
  std::string api_key_env;
  // In seconds, as the config's model section states them; the client
  // counts in whole milliseconds (attempts and connects at least 1).
  double connect_timeout_s = 2;
  double attempt_timeout_s = 30;  // one HTTP attempt (shorter than the call, so a retry fits)
  double timeout_s = 60;          // the whole call, retries and backoff included
  int retries = 2;                // extra attempts after 429, 5xx, timeouts, drops
  double backoff_base_s = 0.25;   // doubled per retry
  double backoff_max_s = 4;       // cap for our own backoff (a server's Retry-After is honoured as sent)
  int max_images = 8;               // image parts allowed in one request
  size_t max_reply_bytes = 16u << 20;
  json_input::Limits reply_limits;  // what a reply's JSON may hold (depth, sizes)
  std::string dialect = "openai";   // dialect_named(): how this server is spoken to and read
  bool tool_calls = true;           // false: routing always by the JSON-in-text prompt
  int context_tokens = 0;           // Ollama's options.num_ctx; 0 = the server's own (OLLAMA_CONTEXT_LENGTH)
  bool reuse_connections = true;    // false: a new connection per request (to measure what reuse saves)
};

// One piece of a user message: text, or an image sent as a base64 data: URL.
struct ContentPart {
  static ContentPart text(std::string text);
  // `mime` is image/png, image/jpeg or image/webp; `bytes` is the encoded file.
  static ContentPart image(std::string bytes, std::string mime);

  bool is_image = false;
  std::string text_or_bytes;
  std::string mime;
};

struct ToolCall {
  std::string id;
  std::string name;
  nlohmann::json arguments = nlohmann::json::object();  // always a JSON object
};

struct ChatRequest {
  std::string system;  // first message when not empty
  // Prepared messages sent after the system message, e.g. an earlier user
  // turn, assistant_tool_calls_message() and tool_result_message().
  nlohmann::json history = nlohmann::json::array();
  std::vector<ContentPart> user;  // the final user message; omitted when empty
  nlohmann::json tools;           // null or OpenAI function definitions
  nlohmann::json tool_choice;     // null, "auto", "none", "required" or {"type":"function",...}
  std::optional<double> temperature;
  std::optional<int> max_tokens;
  // This call's own deadline, when shorter than ClientConfig::timeout_s
  // (e.g. what is left after waiting for a place to call).
  std::optional<long> deadline_ms;
  // Sent as X-Request-Id when not empty, so the model server's log can be
  // joined with the caller's.
  std::string request_id;
};

struct ChatReply {
  std::string text;  // assistant content without reasoning ("" when the model only called tools)
  std::string reasoning;  // what the model thought, when the server sent or the text showed it
  std::vector<ToolCall> tool_calls;
  std::string finish_reason;
  std::string model;  // as the server reports it
  std::optional<long> prompt_tokens;
  std::optional<long> completion_tokens;
  std::string raw_body;
  double latency_ms = 0;  // the whole call, retries included
  int attempts = 0;
  // The wait computed before each retry (attempts - 1 entries); a failed call
  // carries the same list as details.backoff_ms.
  std::vector<long> backoff_ms;
  bool tools_by_prompt = false;  // the call offered its tools in the JSON-in-text prompt
};

// Message builders for ChatRequest::history.
nlohmann::json user_message(const std::vector<ContentPart>& parts);
// The assistant turn that made `calls`, echoed back before the tool results.
nlohmann::json assistant_tool_calls_message(const std::vector<ToolCall>& calls,
                                            const std::string& text = "");
nlohmann::json tool_result_message(const std::string& tool_call_id, const std::string& content);

class ChatClient {
 public:
  // Throws BadArgument naming the field for a bad config, or when
  // api_key_env names a variable that is not set.
  explicit ChatClient(ClientConfig config);
  ~ChatClient();

  // Thread-safe; calls at once use connections of their own.
  ChatReply complete(const ChatRequest& request) const;

  // The JSON body complete() would send now (validates the request the same way).
  nlohmann::json request_body(const ChatRequest& request) const;

  // Whether tools go in the prompt: set by the dialect or tool_calls, or
  // learnt from the server's refusal of them (then for the client's life).
  bool tools_by_prompt() const;

  // The model ids the server lists at <base_url>/models (one GET within
  // timeout_ms, no retries): how a readiness check learns that the server is
  // up and serves config.model. Fails like complete() does.
  std::vector<std::string> list_models(long timeout_ms) const;

  const ClientConfig& config() const { return config_; }
  // The whole call's time (timeout_s).
  std::chrono::milliseconds deadline() const { return std::chrono::milliseconds(deadline_ms_); }
  const std::string& endpoint() const { return endpoint_; }
  const Dialect& dialect() const { return *dialect_; }

 private:
  std::vector<std::string> headers() const;
  nlohmann::json body_for(const ChatRequest& request, bool tools_by_prompt) const;
  ChatReply read_reply(const std::string& body, const ChatRequest& request, bool tools_by_prompt) const;

  ClientConfig config_;
  long deadline_ms_ = 0;      // timeout_s
  long attempt_ms_ = 0;       // attempt_timeout_s
  long connect_ms_ = 0;       // connect_timeout_s
  long backoff_base_ms_ = 0;  // backoff_base_s
  long backoff_max_ms_ = 0;   // backoff_max_s
  const Dialect* dialect_;
  std::unique_ptr<detail::ConnectionPool> pool_;  // null without reuse_connections
  mutable std::atomic<bool> tools_refused_{false};
  std::string base_url_;  // without trailing '/'
  std::string endpoint_;
  std::string api_key_;
};

}  // namespace graft::model
