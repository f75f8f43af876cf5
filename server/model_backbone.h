// The orchestrator's Backbone over the OpenAI-compatible chat client: turns
// protocol-neutral turns into chat-completions requests and back. Each call
// first takes a place at the model gate; the wait counts against the call's
// deadline (the client's deadline_ms).
#pragma once

#include <memory>

#include "answer/answer.h"
#include "mllm/chat_client.h"
#include "model_gate.h"

namespace graft::server {

class ChatBackbone : public answer::Backbone {
 public:
  ChatBackbone(mllm::ClientConfig config, std::shared_ptr<ModelGate> gate)
      : client_(std::move(config)), gate_(std::move(gate)) {}
  answer::ModelReply complete(const answer::ModelRequest& request) const override;
  std::string name() const override { return client_.config().model; }
  const mllm::ChatClient& client() const { return client_; }

 private:
  mllm::ChatClient client_;
  std::shared_ptr<ModelGate> gate_;
};

}  // namespace graft::server
