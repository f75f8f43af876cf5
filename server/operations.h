// The operation catalog: every operation the server offers, once. Each entry
// says how REST reaches it (method, path pattern, who may call it), what its
// request body is (a JSON Schema, with the config's limits filled in), the
// handler that runs it, and how the other surfaces offer it: as an MCP tool
// (POST /mcp), as a symbolic tool in GET /v1/tools, as a function the model
// may route a question to. The router's routes, the MCP tool list and
// /v1/tools are built from it; tests/server/catalog_test.cpp checks the
// served OpenAPI document and the model's routing functions against it.
//
// A handler takes an OperationCall and returns an OperationReply, whichever
// surface called it: REST fills the call from the HTTP request and writes the
// reply as the HTTP response; MCP fills it from a tool call's arguments and
// turns the reply (or the error thrown) into the tool's result.
//
// Adding an operation: write its handler in the server/routes_<module>.cpp of
// its module (declared in routes.h), add its entry to the table in
// operations.cpp, and describe it in openapi/openapi.yaml (the catalog test
// fails until the two agree).
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "http.h"
#include "common/json_input.h"
#include "scene/scene.h"

namespace graft::server {

struct ServerContext;
class Router;

// Who may call an operation: anyone (no key; probes and the built-in files),
// anyone the API keys admit, or only an admin key (front_door.h).
enum class Access { Open, Api, Admin };

// One call of an operation, from REST or from MCP.
class OperationCall {
 public:
  using Params = std::vector<std::pair<std::string, std::string>>;

  // A REST call: `http`'s body is parsed within `json_limits` when asked for.
  OperationCall(Params params, const httplib::Request& http, const json_input::Limits& json_limits);
  // An MCP call: the tool's arguments (an object), with the request id of
  // the HTTP request that carried it.
  OperationCall(Params params, nlohmann::json arguments, std::string request_id);

  // A {name} of the path (an MCP call gets them from its arguments).
  const std::string& param(const std::string& name) const;
  // The arguments as a JSON object: REST parses the body on the first call
  // (an empty body is {}; invalid JSON or a value beyond a limit throws
  // json_input::InputError, a 400 naming the pointer). Handlers that look a
  // scene up ask for it after, so an unknown scene is a 404 before a bad body.
  const nlohmann::json& arguments() const;
  const std::string& request_id() const { return request_id_; }
  // Whether the caller takes `media_type` (image/png) rather than JSON; MCP takes JSON.
  bool accepts(const std::string& media_type) const;
  // The HTTP request, for the operations only REST offers (query parameters,
  // conditional headers, raw uploads); an Internal error for an MCP call.
  const httplib::Request& http() const;

 private:
  Params params_;
  const httplib::Request* http_ = nullptr;
  const json_input::Limits* json_limits_ = nullptr;
  mutable std::optional<nlohmann::json> arguments_;
  std::string request_id_;
};

// What an operation answers: a JSON body or bytes, its status and headers,
// and the version of the scene it was computed on.
struct OperationReply {
  enum class Kind { Json, Bytes, Empty };
  Kind kind = Kind::Json;
  int status = 200;
  nlohmann::json body;       // a Json reply
  std::string bytes;         // a Bytes reply, of content_type
  std::string content_type;  // "image/png", "text/plain; ...", ...
  std::string scene_version;  // the X-Graft-Scene-Version header, when computed on a scene
  std::vector<std::pair<std::string, std::string>> headers;  // further headers

  static OperationReply json(nlohmann::json body, int status = 200);
  // A JSON result computed on `scene`: the version in the header and as the
  // body's "scene_version" member.
  static OperationReply scene_json(const scene::Scene& scene, nlohmann::json body, int status = 200);
  // Bytes computed on `scene` (or on none when it is null): the version in the header only.
  static OperationReply content(std::string bytes, std::string content_type, const scene::Scene* scene = nullptr);
  // A status with no body at all (MCP's 202 for a notification).
  static OperationReply empty(int status);
};

using OperationHandler = std::function<OperationReply(const OperationCall&)>;

struct Operation {
  std::string name;          // its MCP tool name (snake_case); for the others, its own name
  std::string operation_id;  // in openapi/openapi.yaml
  std::string method;        // GET, POST, PUT, DELETE
  std::string path;          // the pattern, "/v1/scenes/{scene_id}/bev/route"
  // Path parameters this operation fixes: the five tools share the route
  // ".../tools/{tool}", each naming its tool ({"tool", "count"}).
  OperationCall::Params fixed_params;
  Access access = Access::Api;
  // Probes (kubelet, load balancers) use the pod's address as Host: the
  // Host allow-list is not applied to /health and /ready.
  bool checks_host = true;
  nlohmann::json request_schema;  // the JSON body's schema; null when the body is not JSON or there is none
  OperationHandler handler;
  bool mcp_tool = false;     // offered by POST /mcp
  std::string description;   // the MCP tool's (and /v1/tools') description
  bool image_reply = false;  // the JSON reply's image.base64 is an image (MCP image content)
  std::string routing_function;  // the function the model may route a question to; empty for none

  // The REST path of this operation, its fixed parameters filled in
  // (".../tools/count"): the path OpenAPI documents.
  std::string documented_path() const;
  // The MCP tool's input schema: the request schema with the path's
  // parameters that are not fixed (scene_id) as required arguments, first.
  nlohmann::json mcp_input_schema() const;
};

// Every operation, in the order the routes are matched and the metrics list
// them, built once at start from the context (its config's limits are in the
// schemas; its handlers capture the context, which must outlive them).
class Catalog {
 public:
  explicit Catalog(const ServerContext& context);
  // The MCP endpoint's handler refers to its catalog: a catalog stays where it is built.
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  const std::vector<Operation>& operations() const { return operations_; }
  // The MCP tool named `name`, or null.
  const Operation* mcp_tool(const std::string& name) const;
  // GET /v1/tools: the symbolic tools in the OpenAI function-calling format.
  nlohmann::json tool_definitions() const;
  // Adds every operation's route to `router`; the operations that share a
  // pattern share its route.
  void add_routes(Router& router) const;

 private:
  std::vector<Operation> operations_;
};

// Runs `operation` for MCP: its reply, or the reply the REST route would have
// sent for the error it threw (the one error shape, with its status).
OperationReply call_for_mcp(const Operation& operation, const OperationCall& call);

}  // namespace graft::server
