// GET /health (the process is up) and GET /ready (scenes are loaded).
#include "routes.h"

namespace graft::server {

void register_health_routes(Router& router, const ServerContext& context) {
  router.get("/health", [](const RouteRequest&, httplib::Response& res) {
    send_json(res, {{"status", "ok"}});
  });

  router.get("/ready", [&context](const RouteRequest&, httplib::Response& res) {
    const auto store = context.registry.require_store();  // 503 while loading
    send_json(res, {{"status", "ready"},
                    {"scenes", store->scenes().size()},
                    {"failed", store->failures().size()},
                    {"load_seconds", store->load_seconds()}});
  });
}

}  // namespace graft::server
