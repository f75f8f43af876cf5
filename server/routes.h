// The router that serves the catalog's operations (operations.h) over HTTP,
// and the handlers of those operations, each in its module's routes_<module>.cpp.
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
//   2. Add its entry (name, method, path, access, request schema, handler)
//      to the table in operations.cpp; REST, MCP and the tests take it from there.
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
#include "operations.h"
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

// Patterns are literal segments and {name} segments: "/v1/scenes/{scene_id}".
// A path that matches no pattern is a 404; one that matches under other
// methods only is a 405 with an Allow header. HEAD is served by GET routes;
// OPTIONS is answered for every known path by the front door (front_door.h).
// The routes are the catalog's operations (operations.h), in its order.
class Router {
 public:
  // `catalog` must outlive the router; bodies are parsed within `json_limits`.
  Router(const Catalog& catalog, const json_input::Limits& json_limits);

  // What a request's method and path match.
  struct Match {
    int route = -1;    // the route to run; -1 when none serves this method
    int pattern = -1;  // index into patterns() of the path's pattern; -1 for an unknown path
    std::vector<std::string_view> parts;  // the path's segments (views into the request's path)
  };
  Match match(const std::string& method, const std::string& path) const;
  // The Allow header for a known path: its methods and OPTIONS, "GET, OPTIONS".
  // Only 405s and OPTIONS need it, so match() does not build it.
  std::string allow(const std::string& path) const;
  // The matched route is an admin operation.
  bool is_admin(const Match& match) const;
  // Every operation of the matched path is open (any method on it needs no key).
  bool is_open(const Match& match) const;
  // The Host allow-list applies to the matched path (not to the probes').
  bool checks_host(const Match& match) const;
  // Every registered pattern once, in registration order (metrics labels).
  const std::vector<std::string>& patterns() const { return patterns_; }

  // Runs the matched route (404 or 405 when there is none); every exception
  // goes through the one mapper.
  void dispatch(const Match& match, const httplib::Request& http, httplib::Response& res) const;

 private:
  struct Route {
    std::string method;
    int pattern;  // index into patterns_
    std::vector<std::string> segments;  // "{name}" marks a parameter
    int literal_count = 0;
    const Operation* operation;
  };
  struct Pattern {
    bool open = true;         // every operation on it is Access::Open
    bool checks_host = false;  // one of them checks the Host
  };
  void add(const Operation& operation);
  static bool matches(const Route& route, const std::vector<std::string_view>& parts);
  void run(const Match& match, const httplib::Request& http, httplib::Response& res) const;
  std::vector<Route> routes_;
  std::vector<std::string> patterns_;
  std::vector<Pattern> pattern_rules_;  // by pattern index
  json_input::Limits json_limits_;
};

// Writes an operation's reply as the HTTP response.
void send_reply(httplib::Response& res, const OperationReply& reply);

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
// description with the config's limits filled in.
OperationHandler embedded_file(const EmbeddedAsset& asset, const Config& config);
// routes_mcp.cpp: POST /mcp, offering `catalog`'s MCP tools.
OperationHandler mcp(const ServerContext& context, const Catalog& catalog);
// routes_scene_writes.cpp: the admin operations.
OperationHandler put_scene(const ServerContext& context);
OperationHandler append_frames(const ServerContext& context);
OperationHandler delete_scene(const ServerContext& context);
OperationHandler reload_scenes(const ServerContext& context);
}  // namespace handlers

}  // namespace graft::server
