// The handlers of the catalog's operations (operations.h), each in its
// module's routes_<module>.cpp, and the context they share; the router that
// serves them over HTTP is router.h.
//
// Adding an operation to a module (e.g. BEV):
//   1. Write its handler in server/routes_bev.cpp (server/CMakeLists.txt
//      compiles every server/*.cpp) and declare it in `handlers` below:
//
//        OperationHandler handlers::bev_route(const ServerContext& context) {
//          return [&context](const OperationCall& call) {
//            const scene::ScenePtr scene = context.scene(call.param("scene_id"));
//            const json_input::Reader args(call.arguments());
//            ... call core, then:
//            return OperationReply::scene_json(*scene, result);
//          };
//        }
//
//   2. Add its entry (name, method, path, access, body and request schema,
//      success replies, handler) to the table in operations.cpp; REST, MCP
//      and the tests take it from there.
//
// Rules for handlers:
//   - Read the arguments with json_input::Reader (common/json_input.h): its
//     refusals carry the field's JSON pointer, which the mapper puts in
//     details.field. Throw graft::Error for other bad input (or let core throw
//     it); never build an error body yourself. The one mapper (error_mapping.h)
//     turns every exception into the one error shape, for REST and MCP alike.
//   - Capture `context` by reference: it outlives the catalog and the server.
//   - context.scene(id) throws 503 while scenes load and 404 for an unknown id;
//     look the scene up before reading the arguments.
//   - Scenes are immutable; hold the ScenePtr for the call, take no locks,
//     and ask for it once (a scene may be replaced while the call runs).
//   - Reply with OperationReply::scene_json for a scene's results, and
//     OperationReply::content for bytes (PNG, JPEG).
//   - Only operations REST alone offers may read call.http() (query
//     parameters, conditional headers, raw uploads).
//   - Settings come from context.config (config.h): bev, ego (ego::Params),
//     model; add a key to config/graft.json and its reader in config.cpp.
//   - Describe the operation in openapi/openapi.yaml; tests go in tests/server/.
#pragma once

#include "http.h"

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/json_input.h"
#include "config.h"
#include "embedded_assets.h"
#include "error_mapping.h"
#include "metrics.h"
#include "operation_call.h"
#include "scene/scene.h"
#include "scene_registry.h"

namespace graft::answer {
class Orchestrator;
}

namespace graft::server {

// What every route module may use. Built once in main, shared read-only.
struct ServerContext {
  const Config& config;
  SceneRegistry& registry;  // routes read through scene(); only the admin routes write
  ServerMetrics& metrics;  // routes that call models record the calls here

  // The loaded scene; throws Unavailable (503) while loading, NotFound (404).
  scene::ScenePtr scene(const std::string& scene_id) const { return registry.scene(scene_id); }
};

// One tool POST /mcp offers: a catalog operation, as MCP calls it.
struct McpTool {
  std::string name;
  std::string description;
  nlohmann::json input_schema;  // the arguments; scene_id first when the path has one
  OperationCall::Params fixed_params;  // the path's parameters the operation fixes
  bool scene_in_path = false;  // the arguments' scene_id is the path's {scene_id}
  bool takes_body = false;     // a POST: the other arguments are its body; else there are none
  bool image_reply = false;    // the reply's image.base64 goes as MCP image content
  OperationHandler handler;
};

// The handlers of the catalog's operations, one group per routes_<module>.cpp.
// Each captures what it needs from `context`, which outlives it.
namespace handlers {
// routes_health.cpp
OperationHandler health();
OperationHandler ready(const ServerContext& context);
// routes_scenes.cpp
OperationHandler list_scenes(const ServerContext& context);
OperationHandler describe_scene(const ServerContext& context);
OperationHandler scene_graph(const ServerContext& context);
// routes_tools.cpp: /v1/tools serves `definitions`, built by the catalog.
OperationHandler list_tools(std::shared_ptr<const nlohmann::json> definitions);
OperationHandler run_tool(const ServerContext& context);
// routes_bev.cpp
OperationHandler bev_relative_direction(const ServerContext& context);
OperationHandler bev_route(const ServerContext& context);
// routes_ego.cpp
OperationHandler list_frames(const ServerContext& context);
OperationHandler frame_image(const ServerContext& context);
OperationHandler rank_frames(const ServerContext& context);
OperationHandler appearance_order(const ServerContext& context);
// routes_answer.cpp: POST /v1/answer; the chat completion routes answer
// through the same orchestrator, and so its model gate.
std::shared_ptr<const answer::Orchestrator> make_orchestrator(const ServerContext& context);
OperationHandler answer(const ServerContext& context, std::shared_ptr<const answer::Orchestrator> orchestrator);
// routes_chat.cpp: GET /v1/models, GET /v1/models/graft/{scene_id} and
// POST /v1/chat/completions, the OpenAI-compatible front door.
OperationHandler list_models(const ServerContext& context);
OperationHandler get_model(const ServerContext& context);
OperationHandler chat_completions(const ServerContext& context,
                                  std::shared_ptr<const answer::Orchestrator> orchestrator);
// routes_metrics.cpp
OperationHandler metrics(const ServerContext& context);
// routes_inspector.cpp: one of the files built into the binary; the API
// description with the limits this server enforces filled in.
OperationHandler embedded_file(const EmbeddedAsset& asset, const Config& config);
// routes_mcp.cpp: POST /mcp, offering `tools` (the catalog fills them once
// it holds every operation).
OperationHandler mcp(const ServerContext& context, std::shared_ptr<const std::vector<McpTool>> tools);
// routes_scene_writes.cpp: the admin operations.
OperationHandler put_scene(const ServerContext& context);
OperationHandler append_frames(const ServerContext& context);
OperationHandler delete_scene(const ServerContext& context);
OperationHandler reload_scenes(const ServerContext& context);
}  // namespace handlers

// The schemas and media types of the catalog's entries that their modules
// define, beside the readers and writers they describe.
// routes_chat.cpp: the chat request body's JSON Schema, as the chat reader
// reads it; its `graft` member is `answer_fields` (the answer request's
// members besides scene_id and question).
nlohmann::json chat_request_schema(nlohmann::json answer_fields);
// routes_mcp.cpp: the JSON-RPC version every MCP message carries.
inline constexpr std::string_view kJsonRpcVersion = "2.0";
// routes_inspector.cpp: the Content-Type an embedded file is served with.
std::string embedded_media_type(std::string_view file_name);

}  // namespace graft::server
