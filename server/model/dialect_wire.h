// The request and reply rewrites some dialects need on top of the OpenAI
// chat-completions format: routing by a JSON-in-text prompt for servers or
// chat templates without tool support, and Ollama's native /api/chat.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "common/json_input.h"
#include "model/chat_client.h"

namespace graft::model::detail {

// Whether an upstream refusal of a request that carried tools is about the
// tools (vLLM without --enable-auto-tool-choice, llama.cpp without --jinja,
// an Ollama model "does not support tools", a hosted model without them).
bool refuses_tools(long status, const std::string& upstream_message);

// `messages` with the tool protocol written as text: the function
// definitions and the reply format appended to the system message (one is
// added when there is none), assistant tool calls as the JSON they stand
// for, tool results as user text (merged into a following user turn, since
// many templates insist that roles alternate). `tools` may be null (a later
// turn that only carries the earlier calls).
nlohmann::json prompt_routing_messages(const nlohmann::json& messages, const nlohmann::json& tools);

// The call a prompt-routed reply's text makes: the first JSON object in it
// with a string "name" among `tools` and an object "arguments" (absent means
// {}), read within `limits`; nullopt when there is none.
std::optional<ToolCall> tool_call_in_text(const std::string& text, const nlohmann::json& tools,
                                          const json_input::Limits& limits);

// Ollama's native endpoint for an OpenAI-style base URL: http://h:11434/v1
// -> http://h:11434/api/chat.
std::string ollama_chat_endpoint(const std::string& base_url);

// An OpenAI chat-completions body as Ollama's /api/chat request: content
// parts as text plus base64 `images`, tool-call arguments as objects, tool
// results naming their function, and `options` carrying num_ctx (when
// context_tokens > 0), num_predict and temperature.
nlohmann::json ollama_chat_request(const nlohmann::json& openai_body, const std::string& token_limit_field,
                                   int context_tokens);

// Ollama's /api/chat reply as a chat.completion (message.thinking kept,
// done_reason as finish_reason, prompt_eval_count/eval_count as usage).
// Throws graft::Error(Upstream, "malformed reply from <endpoint>: ...").
nlohmann::json completion_from_ollama(const nlohmann::json& reply, const std::string& endpoint);

}  // namespace graft::model::detail
