#include "routes.h"

namespace graft::server {

void register_all_routes(Router& router, const ServerContext& context) {
  router.set_json_limits(context.config.limits.request_json);
  register_health_routes(router, context);
  register_scene_routes(router, context);
  register_tool_routes(router, context);
  register_bev_routes(router, context);
  register_ego_routes(router, context);
  register_answer_routes(router, context);
  register_metrics_routes(router, context);
  register_inspector_routes(router, context);
  register_mcp_routes(router, context);
  register_scene_write_routes(router, context);
}

}  // namespace graft::server
