// Model dialects as data: how each kind of model server is spoken to and
// read, in one table (docs/MODEL_DIALECTS.md explains every row). The chat
// client consults a Dialect wherever servers differ; nothing else in the code
// knows one server from another.
#pragma once

#include <string>
#include <vector>

namespace graft::model {

// How routing offers the model its module calls.
enum class ToolRouting {
  // `tools` + `tool_choice: "auto"`; when the server refuses them (a 4xx/5xx
  // whose message is about tools), the client switches to Prompt for good.
  Native,
  // The function definitions go into the system prompt and the model answers
  // with one JSON object {"name", "arguments"} in its text; no tool fields
  // are sent, and earlier tool turns are written as plain text.
  Prompt,
};

// What a reply cut off at the token limit (finish_reason "length") is.
enum class CutOffReply {
  ErrorWhenEmpty,  // a 502 naming model.max_tokens when nothing is left to read
  Error,           // always a 502 naming model.max_tokens
};

struct Dialect {
  std::string name;
  // Where the completion-token limit goes: "max_tokens", or
  // "max_completion_tokens" (OpenAI's reasoning models refuse max_tokens).
  std::string token_limit_field;
  bool sends_temperature = true;  // OpenAI's reasoning models accept only the default
  ToolRouting tool_routing = ToolRouting::Native;
  // Text before a closing </think> with no opening tag is reasoning: chat
  // templates of DeepSeek-R1, QwQ and Qwen3-Thinking put <think> into the
  // prompt, so a server without a reasoning parser returns "...</think>B".
  bool lone_close_ends_reasoning = true;
  // Reply message fields that hold reasoning, never the answer (read only to
  // say why an empty reply is empty).
  std::vector<std::string> reasoning_fields;
  CutOffReply cut_off = CutOffReply::ErrorWhenEmpty;
  // Ollama: POST <server>/api/chat (its native API, which takes
  // options.num_ctx) instead of <base_url>/chat/completions.
  bool ollama_native_api = false;
};

// The dialect named `name` (openai, openai-reasoning, vllm, llama.cpp,
// ollama), or null.
const Dialect* find_dialect(const std::string& name);
// The same; an unknown name throws graft::Error(BadArgument) naming
// model.dialect and the known names.
const Dialect& dialect_named(const std::string& name);

// The known names, comma-separated in the table's order.
std::string dialect_list();

}  // namespace graft::model
