// GET /health (the process is up) and GET /ready (scenes are loaded and, when
// model.check_ready is on, the model server lists the configured model; with
// live.ready_while_store_down false, the scene store is up).
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "model_backbone.h"
#include "routes.h"

namespace graft::server {
namespace {

// Asks <base_url>/models every model.check_interval_s on a thread of its own
// (each ask within that time), so /ready
// only reads the last answer: a probe never waits on the model server (probe
// timeouts are often 1 s), and a probe storm never becomes a storm on it.
class ModelReadiness {
 public:
  ModelReadiness(const model::ClientConfig& config, std::chrono::milliseconds interval)
      : client_(config), interval_(interval), checker_([this] { run(); }) {}
  ~ModelReadiness() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    checker_.join();
  }

  // Nothing when ready, else why not.
  std::optional<std::string> problem() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return problem_;
  }
  const std::string& model() const { return client_.config().model; }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      lock.unlock();
      std::optional<std::string> answer = ask();
      lock.lock();
      problem_ = std::move(answer);
      wake_.wait_for(lock, interval_, [this] { return stopping_; });
    }
  }

  std::optional<std::string> ask() const {
    std::vector<std::string> served;
    try {
      served = client_.list_models(static_cast<long>(interval_.count()));
    } catch (const Error& e) {
      return std::string("the model server is not ready: ") + e.what();
    }
    for (const std::string& id : served) {
      if (id == model()) return std::nullopt;
    }
    std::string list;
    for (const std::string& id : served) list += (list.empty() ? "" : ", ") + id;
    return "the model server does not serve model.model '" + model() + "' (it lists: " +
           (list.empty() ? "nothing" : list) + ")";
  }

  const model::ChatClient client_;
  const std::chrono::milliseconds interval_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::optional<std::string> problem_ = std::string("the first check of the model list is under way");
  std::thread checker_;  // last: starts once everything it reads exists
};

}  // namespace

OperationHandler handlers::health() {
  return [](const OperationCall&) { return OperationReply::json({{"status", "ok"}}); };
}

OperationHandler handlers::ready(const ServerContext& context) {
  const model::ModelSettings& model = context.config.model;
  std::shared_ptr<ModelReadiness> readiness;
  if (model.check_ready && !model.client.base_url.empty()) {
    readiness = std::make_shared<ModelReadiness>(
        model_client_config(model, context.config.limits.model_json, false),
        std::chrono::milliseconds(std::max(1L, static_cast<long>(model.check_interval_s * 1000))));
  }
  return [&context, readiness](const OperationCall&) {
    const auto catalog = context.registry.require_catalog();  // 503 while loading
    const auto store = context.registry.store_status();
    if (store && !store->up && !context.config.scene_store.ready_while_store_down) {
      throw Error(ErrorKind::Unavailable, "the scene store is down: " + store->error);
    }
    nlohmann::json body = {{"status", "ready"},
                           {"scenes", catalog->scenes.size()},
                           {"failed", catalog->failures.size()},
                           {"load_seconds", catalog->load_seconds}};
    if (readiness) {
      if (const auto problem = readiness->problem()) {
        throw Error(ErrorKind::Unavailable, *problem, {{"model", readiness->model()}});
      }
      body["model"] = readiness->model();
    }
    return OperationReply::json(std::move(body));
  };
}

}  // namespace graft::server
