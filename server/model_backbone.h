// The orchestrator's Backbone over the OpenAI-compatible chat client: turns
// protocol-neutral turns into chat-completions requests and back.
#pragma once

#include "answer/answer.h"
#include "mllm/chat_client.h"

namespace graft::server {

class ChatBackbone : public answer::Backbone {
 public:
  explicit ChatBackbone(mllm::ClientConfig config) : client_(std::move(config)) {}
  answer::ModelReply complete(const answer::ModelRequest& request) const override;
  std::string name() const override { return client_.config().model; }
  const mllm::ChatClient& client() const { return client_; }

 private:
  mllm::ChatClient client_;
};

}  // namespace graft::server
