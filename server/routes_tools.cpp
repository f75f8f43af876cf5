// GET /v1/tools and POST /v1/scenes/{scene_id}/tools/{tool}: the five symbolic tools.
#include "routes.h"
#include "wire/wire.h"
#include "tools/tools.h"

namespace graft::server {

// The definitions never change while the server runs: the body is built once.
OperationHandler handlers::list_tools(std::shared_ptr<const nlohmann::json> definitions) {
  return [definitions](const OperationCall&) { return OperationReply::json({{"tools", *definitions}}); };
}

// The arguments are the tool's; run_tool validates them (400 naming the
// field) and answers 404 for an unknown tool or class.
OperationHandler handlers::run_tool(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const std::string& tool = call.param("tool");
    // Assigned key by key: a braced initializer list would deep-copy the result.
    nlohmann::json body = nlohmann::json::object();
    body["scene_id"] = scene->id();
    body["tool"] = tool;
    body["result"] = wire::run_tool(*scene, tool, call.arguments());
    return OperationReply::scene_json(*scene, std::move(body));
  };
}

}  // namespace graft::server
