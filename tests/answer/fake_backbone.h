// An in-process Backbone for orchestrator tests: scripted replies in order,
// every request recorded, and failures injected by scripting an Error.
#pragma once

#include <deque>
#include <mutex>
#include <variant>

#include "answer/answer.h"

namespace graft::answer::testing {

class FakeBackbone : public Backbone {
 public:
  using Scripted = std::variant<ModelReply, Error>;

  void script(ModelReply reply) { replies_.push_back(std::move(reply)); }
  void script_text(const std::string& text) {
    ModelReply r;
    r.text = text;
    r.latency_ms = 1.5;
    script(r);
  }
  void script_call(const std::string& name, nlohmann::json arguments) {
    ModelReply r;
    r.tool_calls.push_back({"call_1", name, std::move(arguments)});
    script(r);
  }
  void script_error(Error error) { replies_.push_back(std::move(error)); }

  ModelReply complete(const ModelRequest& request) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(request);
    if (replies_.empty()) throw Error(ErrorKind::Internal, "fake backbone: no reply scripted");
    Scripted next = std::move(replies_.front());
    replies_.pop_front();
    if (auto* error = std::get_if<Error>(&next)) throw *error;
    return std::get<ModelReply>(next);
  }
  std::string name() const override { return "fake-vlm"; }

  const std::vector<ModelRequest>& requests() const { return requests_; }

 private:
  mutable std::mutex mutex_;
  mutable std::deque<Scripted> replies_;
  mutable std::vector<ModelRequest> requests_;
};

}  // namespace graft::answer::testing
