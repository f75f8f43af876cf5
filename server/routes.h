// The server's flat route table and how a module plugs into it.
//
// Adding routes for a module (e.g. BEV):
//   1. Write server/routes_bev.cpp (server/CMakeLists.txt compiles every
//      server/*.cpp, so no build change is needed):
//
//        #include "routes.h"
//        namespace graft::server {
//        void register_bev_routes(Router& router, const ServerContext& context) {
//          router.post("/v1/scenes/{scene_id}/bev/route",
//                      [&context](const RouteRequest& req, httplib::Response& res) {
//                        scene::ScenePtr scene = context.scene(req.param("scene_id"));
//                        const nlohmann::json body = req.json_object();
//                        const json_input::Reader args(body);
//                        ... call core, then:
//                        send_json(res, result);
//                      });
//        }
//        }  // namespace graft::server
//
//   2. Declare register_bev_routes below and call it in register_all_routes()
//      (routes.cpp), one line each.
//
// Rules for handlers:
//   - Read the body with json_input::Reader (common/json_input.h): its
//     refusals carry the field's JSON pointer, which the mapper puts in
//     details.field. Throw graft::Error for other bad input (or let core throw
//     it); never write an error body yourself. The one mapper (error_mapping.h)
//     turns every exception into the one error shape.
//   - Capture `context` by reference: it outlives the router and the server.
//   - context.scene(id) throws 503 while scenes load and 404 for an unknown id.
//   - Scenes are immutable; hold the ScenePtr for the request, take no locks,
//     and ask for it once (a scene may be replaced while the request runs).
//   - Reply with send_scene_json / set_scene_version for a scene's results.
//   - For bytes (PNG, JPEG) use res.set_content(bytes, "image/png").
//   - Settings come from context.config (config.h): bev, ego (ego::Params),
//     model; add a key to config/graft.json and its reader in config.cpp.
//   - Describe the route in openapi/openapi.yaml; tests go in tests/server/.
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
#include "error_mapping.h"
#include "metrics.h"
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

// One matched request: the HTTP request plus the {name} parts of the path.
struct RouteRequest {
  const httplib::Request& http;
  std::vector<std::pair<std::string, std::string>> params;
  const json_input::Limits& json_limits;  // limits.request_json

  const std::string& param(const std::string& name) const;
  // The body as a JSON object, parsed by json_input within json_limits; an
  // empty body is {}. Invalid JSON, a value beyond a limit or another JSON
  // type throws json_input::InputError: a 400 naming the pointer.
  nlohmann::json json_object() const;
};

using RouteHandler = std::function<void(const RouteRequest&, httplib::Response&)>;

// Patterns are literal segments and {name} segments: "/v1/scenes/{scene_id}".
// A path that matches no pattern is a 404; one that matches under other
// methods only is a 405 with an Allow header. HEAD is served by GET routes;
// OPTIONS is answered for every known path by the front door (front_door.h).
class Router {
 public:
  void get(const std::string& pattern, RouteHandler handler);
  void post(const std::string& pattern, RouteHandler handler);
  // Who may call a route: anyone the API keys admit, or only an admin key.
  enum class Access { Api, Admin };
  void add(const std::string& method, const std::string& pattern, RouteHandler handler,
           Access access = Access::Api);
  // A write (scenes, reload): the front door admits admin keys only, and the
  // intake applies the admin body rules (front_door.h).
  void admin(const std::string& method, const std::string& pattern, RouteHandler handler);
  // What request bodies are parsed within (RouteRequest::json_object).
  void set_json_limits(const json_input::Limits& limits) { json_limits_ = limits; }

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
  bool is_admin(const Match& match) const;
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
    RouteHandler handler;
    Access access = Access::Api;
  };
  static bool matches(const Route& route, const std::vector<std::string_view>& parts);
  void run(const Match& match, const httplib::Request& http, httplib::Response& res) const;
  std::vector<Route> routes_;
  std::vector<std::string> patterns_;
  json_input::Limits json_limits_;
};

// Every reply computed on a scene carries its version (scene::SceneVersion):
// the X-Graft-Scene-Version header ("3-ab12cd34ef567890"), set on bytes
// replies (PNG, JPEG) too, and for JSON replies also the "scene_version" member.
void set_scene_version(httplib::Response& res, const scene::Scene& scene);
void send_scene_json(httplib::Response& res, const scene::Scene& scene, nlohmann::json body, int status = 200);

// One function per module, each in its own routes_<module>.cpp.
void register_health_routes(Router& router, const ServerContext& context);
void register_scene_routes(Router& router, const ServerContext& context);
void register_tool_routes(Router& router, const ServerContext& context);
void register_bev_routes(Router& router, const ServerContext& context);
void register_ego_routes(Router& router, const ServerContext& context);
// POST /v1/answer; it registers the chat routes below with its orchestrator.
void register_answer_routes(Router& router, const ServerContext& context);
// POST /v1/chat/completions and GET /v1/models: the OpenAI-compatible front
// door, answering through the orchestrator /v1/answer uses.
void register_chat_routes(Router& router, const ServerContext& context,
                          std::shared_ptr<const answer::Orchestrator> orchestrator);
void register_metrics_routes(Router& router, const ServerContext& context);
// GET /, the inspector's files and GET /openapi.yaml, built into the binary.
void register_inspector_routes(Router& router, const ServerContext& context);
// POST /mcp: the same operations as MCP tools, dispatched through `router`.
void register_mcp_routes(Router& router, const ServerContext& context);
// PUT/DELETE /v1/scenes/{scene_id}, POST .../frames and /v1/admin/reload (admin routes).
void register_scene_write_routes(Router& router, const ServerContext& context);

// Calls every register_*_routes above.
void register_all_routes(Router& router, const ServerContext& context);

}  // namespace graft::server
