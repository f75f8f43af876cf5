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
#include "common/json_input.h"
#include "model/chat_client.h"
#include "model/model_settings.h"
#include "metrics.h"
#include "model_gate.h"

namespace graft::server {

// The chat client's settings as the model section has them, with the reply
// limits of limits.model_json. A key variable that is unset or empty
// (compose's `${KEY:-}`) means no Authorization header (local servers need
// none); `warn` says so once, at start-up.
model::ClientConfig model_client_config(const model::ModelSettings& model, const json_input::Limits& reply_limits,
                                       bool warn);

class ChatBackbone : public answer::Backbone {
 public:
  // Every call is counted in `metrics` by outcome, with its duration.
  // `max_tokens`: the completion tokens each call asks for (model.max_tokens).
  ChatBackbone(model::ClientConfig config, int max_tokens, std::shared_ptr<ModelGate> gate, ServerMetrics& metrics)
      : client_(std::move(config)), max_tokens_(max_tokens), gate_(std::move(gate)), metrics_(metrics) {}
  answer::ModelReply complete(const answer::ModelRequest& request) const override;
  std::unique_ptr<Admission> admit() const override;
  std::string name() const override { return client_.config().model; }
  const model::ChatClient& client() const { return client_; }

 private:
  answer::ModelReply call(const answer::ModelRequest& request) const;

  model::ChatClient client_;
  int max_tokens_;
  std::shared_ptr<ModelGate> gate_;
  ServerMetrics& metrics_;
};

// The configured model server, or none when no base_url is set; its gate's
// load is what `metrics` reports as model calls in flight and queued.
std::shared_ptr<const ChatBackbone> make_chat_backbone(const model::ModelSettings& model,
                                                       const json_input::Limits& reply_limits,
                                                       ServerMetrics& metrics);

}  // namespace graft::server
