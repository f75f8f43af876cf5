#include "model_backbone.h"

#include <cstdio>
#include <cstdlib>
#include <optional>

#include "common/error.h"

namespace graft::server {
namespace {

std::vector<model::ContentPart> parts_of(const answer::ModelMessage& message) {
  std::vector<model::ContentPart> parts;
  if (!message.text.empty()) parts.push_back(model::ContentPart::text(message.text));
  for (const auto& image : message.images) parts.push_back(model::ContentPart::image(image.bytes, image.mime));
  return parts;
}

std::vector<model::ToolCall> calls_of(const answer::ModelMessage& message) {
  std::vector<model::ToolCall> calls;
  // The arguments were serialized from what the model sent (below), so they parse.
  for (const auto& c : message.tool_calls) calls.push_back({c.id, c.name, nlohmann::json::parse(c.arguments)});
  return calls;
}

// The admission the calling thread holds (handlers run an answer on one
// thread): its calls use its place instead of queueing again, and the first
// of them gets the deadline that started when the admission began to wait.
struct HeldPlace {
  const ModelGate* gate = nullptr;
  ModelGate::Clock::time_point deadline;
  bool deadline_used = false;
};
thread_local HeldPlace held_place;

class GateAdmission : public answer::Backbone::Admission {
 public:
  GateAdmission(ModelGate& gate, ModelGate::Clock::time_point deadline)
      : slot_(gate.enter(deadline)), outer_(held_place) {
    held_place = {&gate, deadline, false};
  }
  ~GateAdmission() override { held_place = outer_; }

 private:
  ModelGate::Slot slot_;
  HeldPlace outer_;
};

ServerMetrics::ModelOutcome outcome_of(const Error& e) {
  using Outcome = ServerMetrics::ModelOutcome;
  switch (e.kind()) {
    case ErrorKind::UpstreamTimeout: return Outcome::Timeout;
    case ErrorKind::Upstream: return Outcome::UpstreamError;
    case ErrorKind::RateLimited: return Outcome::RateLimited;
    case ErrorKind::BadArgument: return Outcome::BadArgument;
    default: return Outcome::Error;
  }
}

}  // namespace

model::ClientConfig model_client_config(const model::ModelSettings& model, const json_input::Limits& reply_limits,
                                       bool warn) {
  model::ClientConfig c = model.client;
  c.reply_limits = reply_limits;
  const char* key = c.api_key_env.empty() ? nullptr : std::getenv(c.api_key_env.c_str());
  if (!c.api_key_env.empty() && (key == nullptr || *key == '\0')) {
    if (warn) {
      std::fprintf(stderr, "graft-server: %s is not set or empty; calling %s without an API key\n",
                   c.api_key_env.c_str(), c.base_url.c_str());
    }
    c.api_key_env.clear();
  }
  return c;
}

std::shared_ptr<const ChatBackbone> make_chat_backbone(const model::ModelSettings& model,
                                                       const json_input::Limits& reply_limits,
                                                       ServerMetrics& metrics) {
  if (model.client.base_url.empty()) return nullptr;
  auto gate = std::make_shared<ModelGate>(model.max_concurrent, model.max_queue);
  metrics.watch_model_gate(gate);
  return std::make_shared<ChatBackbone>(model_client_config(model, reply_limits, true), model.max_tokens, std::move(gate),
                                        metrics);
}

std::unique_ptr<answer::Backbone::Admission> ChatBackbone::admit() const {
  const auto started = ModelGate::Clock::now();
  const auto deadline = started + client_.deadline();
  try {
    return std::make_unique<GateAdmission>(*gate_, deadline);
  } catch (const Error& e) {  // refused at the gate (429) or timed out in its queue (504): a model call not made
    metrics_.record_model_call(outcome_of(e), std::chrono::duration<double>(ModelGate::Clock::now() - started).count());
    throw;
  }
}

answer::ModelReply ChatBackbone::complete(const answer::ModelRequest& request) const {
  const auto started = ModelGate::Clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(ModelGate::Clock::now() - started).count(); };
  using Outcome = ServerMetrics::ModelOutcome;
  try {
    answer::ModelReply reply = call(request);
    metrics_.record_model_call(Outcome::Ok, seconds());
    return reply;
  } catch (const Error& e) {
    metrics_.record_model_call(outcome_of(e), seconds());
    throw;
  } catch (...) {
    metrics_.record_model_call(Outcome::Error, seconds());
    throw;
  }
}

answer::ModelReply ChatBackbone::call(const answer::ModelRequest& request) const {
  auto deadline = ModelGate::Clock::now() + client_.deadline();
  std::optional<ModelGate::Slot> own_place;
  if (held_place.gate == gate_.get()) {
    if (!held_place.deadline_used) deadline = held_place.deadline;
    held_place.deadline_used = true;
  } else {
    own_place.emplace(gate_->enter(deadline));
  }
  model::ChatRequest chat;
  chat.deadline_ms = std::chrono::ceil<std::chrono::milliseconds>(deadline - ModelGate::Clock::now()).count();
  chat.temperature = 0.0;  // answers should be reproducible (dialects whose models refuse it send none)
  chat.max_tokens = max_tokens_;  // servers default to unbounded: a rambling reply would burn the deadline
  if (!request.tools.empty()) chat.tools = nlohmann::json::parse(request.tools);  // the wire layer's definitions
  chat.request_id = request.request_id;
  // Only a routing call carries tools; tool_choice goes with them and never alone
  // (vLLM needs --enable-auto-tool-choice for it, llama.cpp --jinja).
  if (!request.tools.empty()) chat.tool_choice = "auto";
  // A final user turn goes out as the client's `user` part (sent last, and
  // where the image cap applies); anything earlier is history, in order.
  const size_t last_user = !request.messages.empty() && request.messages.back().role == "user"
                               ? request.messages.size() - 1
                               : request.messages.size();
  for (size_t i = 0; i < request.messages.size(); ++i) {
    const auto& m = request.messages[i];
    if (m.role == "system") {
      chat.system += (chat.system.empty() ? "" : "\n") + m.text;
    } else if (i == last_user) {
      chat.user = parts_of(m);
    } else if (m.role == "user") {
      chat.history.push_back(model::user_message(parts_of(m)));
    } else if (m.role == "assistant") {
      chat.history.push_back(model::assistant_tool_calls_message(calls_of(m), m.text));
    } else if (m.role == "tool") {
      chat.history.push_back(model::tool_result_message(m.tool_call_id, m.text));
    }
  }
  const model::ChatReply reply = client_.complete(chat);
  answer::ModelReply out;
  out.text = reply.text;
  for (const auto& c : reply.tool_calls) out.tool_calls.push_back({c.id, c.name, c.arguments.dump()});
  out.model = reply.model;
  out.usage = {reply.prompt_tokens, reply.completion_tokens, reply.attempts};
  out.raw = reply.raw_body;
  out.latency_ms = reply.latency_ms;
  return out;
}

}  // namespace graft::server
