// An in-process Backbone for orchestrator tests: scripted replies in order,
// every request recorded, failures injected by scripting an Error, and
// admissions counted (or refused) with whether each call ran inside one.
#pragma once

#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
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
  void script_call(const std::string& name, const nlohmann::json& arguments) {
    ModelReply r;
    r.tool_calls.push_back({"call_1", name, arguments.dump()});
    script(r);
  }
  void script_error(Error error) { replies_.push_back(std::move(error)); }
  void refuse_admission(Error error) { refusal_ = std::move(error); }

  std::unique_ptr<Admission> admit() const override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++admissions_;
    if (refusal_) throw *refusal_;
    return std::make_unique<Held>(*this);
  }

  ModelReply complete(const ModelRequest& request) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    requests_.push_back(request);
    calls_inside_admission_.push_back(held_ > 0);
    if (replies_.empty()) throw Error(ErrorKind::Internal, "fake backbone: no reply scripted");
    Scripted next = std::move(replies_.front());
    replies_.pop_front();
    if (auto* error = std::get_if<Error>(&next)) throw *error;
    return std::get<ModelReply>(next);
  }
  std::string name() const override { return "fake-vlm"; }

  const std::vector<ModelRequest>& requests() const { return requests_; }
  int admissions() const { return admissions_; }
  // Per recorded request: whether an admission was held when it was made.
  const std::vector<bool>& calls_inside_admission() const { return calls_inside_admission_; }

 private:
  class Held : public Admission {
   public:
    explicit Held(const FakeBackbone& owner) : owner_(owner) { ++owner_.held_; }
    ~Held() override { --owner_.held_; }

   private:
    const FakeBackbone& owner_;
  };

  mutable std::mutex mutex_;
  std::optional<Error> refusal_;
  mutable int admissions_ = 0;
  mutable int held_ = 0;
  mutable std::vector<bool> calls_inside_admission_;
  mutable std::deque<Scripted> replies_;
  mutable std::vector<ModelRequest> requests_;
};

}  // namespace graft::answer::testing
