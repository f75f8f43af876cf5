// The orchestrator's Backbone over the OpenAI-compatible chat client: turns
// protocol-neutral turns into chat-completions requests and back, in the
// dialect the configured model server speaks (model.* settings). An answer
// takes its place at the model gate before its evidence is gathered (admit)
// and its calls run in that place; a call made outside any admission takes a
// place of its own. The wait counts against the first call's deadline (the
// client's deadline_ms).
#pragma once

#include <memory>

#include "answer/answer.h"
#include "config.h"
#include "mllm/chat_client.h"
#include "model_gate.h"

namespace graft::server {

// The chat client's settings from the config's model section. A key variable
// that is unset or empty (compose's `${KEY:-}`) means no Authorization header
// (local servers need none); `warn` says so once, at start-up.
mllm::ClientConfig model_client_config(const ModelSettings& model, const json_input::Limits& reply_limits,
                                       bool warn);

class ChatBackbone : public answer::Backbone {
 public:
  ChatBackbone(mllm::ClientConfig config, const ModelSettings& dialect, std::shared_ptr<ModelGate> gate)
      : client_(std::move(config)), max_tokens_(dialect.max_tokens), tool_calls_(dialect.tool_calls),
        gate_(std::move(gate)) {}
  // Throws InvalidRequest before any call when the request needs tool calling
  // and model.tool_calls is off.
  answer::ModelReply complete(const answer::ModelRequest& request) const override;
  std::unique_ptr<Admission> admit() const override;
  std::string name() const override { return client_.config().model; }
  const mllm::ChatClient& client() const { return client_; }

 private:
  mllm::ChatClient client_;
  int max_tokens_;
  bool tool_calls_;
  std::shared_ptr<ModelGate> gate_;
};

// The configured model server, or none when no base_url is set.
std::shared_ptr<const ChatBackbone> make_chat_backbone(const ModelSettings& model,
                                                       const json_input::Limits& reply_limits);

}  // namespace graft::server
