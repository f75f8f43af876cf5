#include "model/dialect.h"

#include "common/error.h"

namespace graft::model {
namespace {

// The one table. Every server's reasoning shape is read by every dialect
// that may meet it: <think> blocks and a lone </think> in the text, and the
// separate fields their reasoning parsers fill.
const std::vector<Dialect>& table() {
  static const std::vector<Dialect> dialects = {
      // Any OpenAI-compatible server, and OpenAI's own non-reasoning models.
      {"openai", "max_tokens", true, ToolRouting::Native, true, {"reasoning_content", "reasoning"},
       CutOffReply::ErrorWhenEmpty, false},
      // OpenAI's o-series and gpt-5 models: the reasoning stays on the server
      // and is billed in max_completion_tokens, so a cut-off reply is always
      // a reply that ran out while thinking or mid-answer.
      {"openai-reasoning", "max_completion_tokens", false, ToolRouting::Native, false, {},
       CutOffReply::Error, false},
      // vLLM: with --reasoning-parser the reasoning is in reasoning_content
      // (newer releases: reasoning); without one it is text ending in </think>.
      {"vllm", "max_tokens", true, ToolRouting::Native, true, {"reasoning_content", "reasoning"},
       CutOffReply::ErrorWhenEmpty, false},
      // llama.cpp's server: --reasoning-format deepseek (its default) fills
      // reasoning_content, none leaves <think> blocks in the text; tools need --jinja.
      {"llama.cpp", "max_tokens", true, ToolRouting::Native, true, {"reasoning_content"},
       CutOffReply::ErrorWhenEmpty, false},
      // Ollama's native /api/chat: options.num_ctx, options.num_predict, and
      // the reasoning in message.thinking.
      {"ollama", "num_predict", true, ToolRouting::Native, true, {"thinking"}, CutOffReply::ErrorWhenEmpty,
       true},
  };
  return dialects;
}

}  // namespace

const Dialect* find_dialect(const std::string& name) {
  for (const Dialect& d : table()) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

const Dialect& dialect_named(const std::string& name) {
  if (const Dialect* d = find_dialect(name)) return *d;
  throw Error(ErrorKind::BadArgument, "model.dialect '" + name + "' is not one of " + dialect_list(),
              {{"field", "model.dialect"}});
}

std::string dialect_list() {
  std::string names;
  for (const Dialect& d : table()) names += (names.empty() ? "" : ", ") + d.name;
  return names;
}

}  // namespace graft::model
