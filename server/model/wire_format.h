// The OpenAI chat-completions wire format: what we send and how we read what
// comes back, tolerant of the ways vLLM, llama.cpp and Ollama differ.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "common/json_input.h"
#include "model/chat_client.h"
#include "model/dialect.h"

namespace graft::model::detail {

// Number of image_url parts anywhere in a messages array.
int count_images(const nlohmann::json& messages);

// What an upstream error body says, in either shape real servers send:
// {"error": {"message", "type" or "code"}} (OpenAI, vLLM, llama.cpp) or vLLM's
// older {"object": "error", "message", "type"}. `message` is the (shortened)
// body itself when it is neither or when the one reader refuses it within
// `limits`; `type` is empty when the body names none.
struct UpstreamError {
  std::string message;
  std::string type;
};
UpstreamError upstream_error(const std::string& body, const json_input::Limits& limits = {});

// Reasoning models (Qwen3, DeepSeek-R1 and their llama.cpp/vLLM builds without
// a reasoning parser) put their thinking in <think>...</think> before the
// answer. `answer` is the text without those blocks (an unclosed block, cut
// off while thinking, leaves only what came before it) and, when
// `lone_close_ends_reasoning`, without everything up to a closing </think>
// that has no opening tag (the template put <think> into the prompt, as
// vLLM's reasoning parsers read it); `reasoning` is what was removed.
struct SplitText {
  std::string answer;
  std::string reasoning;
};
SplitText split_reasoning(const std::string& text, bool lone_close_ends_reasoning = true);

// A reply body as JSON, read by json_input within `limits`. Throws
// graft::Error(Upstream, "malformed reply from <endpoint>: <reason>") when
// the reader refuses it (the reason carries the JSON pointer).
nlohmann::json parse_body(const std::string& body, const std::string& endpoint, const json_input::Limits& limits = {});

// Reads a chat.completion into `reply` (text without reasoning, tool calls,
// finish reason, usage, model, the reasoning removed or sent in the
// dialect's reasoning fields). Tool-call arguments sent as a JSON string are
// read within `limits`. Throws graft::Error(Upstream, "malformed reply from
// <endpoint>: <reason>") when they are refused or `parsed` is not a chat
// completion.
void read_completion(const nlohmann::json& parsed, const std::string& endpoint, const Dialect& dialect,
                     ChatReply& reply, const json_input::Limits& limits = {});

}  // namespace graft::model::detail
