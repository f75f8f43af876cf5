// GET /health (the process is up) and GET /ready (scenes are loaded and, when
// model.check_ready is on, the model server lists the configured model).
#include <chrono>
#include <mutex>

#include "model_backbone.h"
#include "routes.h"

namespace graft::server {
namespace {

// Asks <base_url>/models at most once per kCacheFor, so a probe storm (every
// replica's kubelet, a load balancer) never turns into a storm on the model
// server; the last answer is reused meanwhile.
class ModelReadiness {
 public:
  explicit ModelReadiness(const mllm::ClientConfig& config) : client_(config) {}

  // Nothing when ready, else why not.
  std::optional<std::string> problem() {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    if (checked_ && now - checked_at_ < kCacheFor) return problem_;
    problem_ = ask();
    checked_ = true;
    checked_at_ = now;
    return problem_;
  }
  const std::string& model() const { return client_.config().model; }

 private:
  static constexpr std::chrono::seconds kCacheFor{2};
  static constexpr long kTimeoutMs = 2000;

  std::optional<std::string> ask() const {
    std::vector<std::string> served;
    try {
      served = client_.list_models(kTimeoutMs);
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

  const mllm::ChatClient client_;
  std::mutex mutex_;
  bool checked_ = false;
  std::chrono::steady_clock::time_point checked_at_;
  std::optional<std::string> problem_;
};

}  // namespace

void register_health_routes(Router& router, const ServerContext& context) {
  router.get("/health", [](const RouteRequest&, httplib::Response& res) {
    send_json(res, {{"status", "ok"}});
  });

  const ModelSettings& model = context.config.model;
  std::shared_ptr<ModelReadiness> readiness;
  if (model.check_ready && !model.base_url.empty()) {
    readiness = std::make_shared<ModelReadiness>(
        model_client_config(model, context.config.limits.model_json, false));
  }
  router.get("/ready", [&context, readiness](const RouteRequest&, httplib::Response& res) {
    const auto store = context.registry.require_store();  // 503 while loading
    nlohmann::json body = {{"status", "ready"},
                           {"scenes", store->scenes().size()},
                           {"failed", store->failures().size()},
                           {"load_seconds", store->load_seconds()}};
    if (readiness) {
      if (const auto problem = readiness->problem()) {
        throw Error(ErrorKind::Unavailable, *problem, {{"model", readiness->model()}});
      }
      body["model"] = readiness->model();
    }
    send_json(res, body);
  });
}

}  // namespace graft::server
