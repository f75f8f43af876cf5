// GET /v1/tools and POST /v1/scenes/{scene_id}/tools/{tool}: the five symbolic tools.
#include "routes.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::server {

void register_tool_routes(Router& router, const ServerContext& context) {
  // The definitions never change while the server runs: build the body once.
  router.get("/v1/tools", [body = nlohmann::json{{"tools", wire::tool_definitions()}}](
                              const RouteRequest&, httplib::Response& res) {
    send_json(res, body);
  });

  // The body is the tool's arguments; run_tool validates them (400 naming the
  // field) and answers 404 for an unknown tool or class.
  router.post("/v1/scenes/{scene_id}/tools/{tool}",
              [&context](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const std::string& tool = req.param("tool");
                // Assigned key by key: a braced initializer list would deep-copy the result.
                nlohmann::json body = nlohmann::json::object();
                body["scene_id"] = scene->id;
                body["tool"] = tool;
                body["result"] = wire::run_tool(*scene, tool, req.json_object());
                send_scene_json(res, *scene, std::move(body));
              });
}

}  // namespace graft::server
