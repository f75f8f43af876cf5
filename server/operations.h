// The operation catalog: every operation the server offers, once. Each entry
// says how REST reaches it (method, path pattern, who may call it), what its
// request body is (none, or its media types and, for JSON, its JSON Schema
// with the config's limits filled in), what it answers on success (status,
// media type, the OpenAPI schema named for it), the handler that runs it,
// and how the other surfaces offer it: as an MCP tool (POST /mcp), as a
// symbolic tool in GET /v1/tools, as a function the model may route a
// question to. The router's routes, the MCP tool list and /v1/tools are built
// from it. tests/server/catalog_test.cpp checks the served OpenAPI document
// against it (the same operations, methods, paths, key classes, request
// bodies with their schemas' types, enums and limits, and success replies
// with their schemas) and the model's routing functions;
// tests/server/openapi_responses_test.cpp validates the real replies against
// the schemas it names.
//
// A handler takes an OperationCall and returns an OperationReply
// (operation_call.h), whichever surface called it.
//
// Adding an operation: write its handler in the server/routes_<module>.cpp of
// its module (declared in routes.h), add its entry to the table in
// operations.cpp (its body and request schema, built from the limits its
// reader enforces, and its success replies), and describe it in
// openapi/openapi.yaml with the same body and a components/schemas entry per
// JSON reply (the catalog test fails until the two agree).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "operation_call.h"

namespace graft::server {

struct ServerContext;

// Whether a request carries a body: none is read; one may be left out (an
// empty body reads as {}); one must be sent.
enum class Body { None, Optional, Required };

// One reply an operation answers on success.
struct SuccessReply {
  int status = 200;
  std::string media_type;  // without parameters; empty for a reply without a body (MCP's 202)
  // The OpenAPI schema of a JSON reply: a components/schemas name
  // ("SceneWritten") or a schema file ("./scene.schema.json"); empty for the
  // other media types (an image, text).
  std::string schema;
};

// Who may call an operation: anyone (no key; probes and the built-in files),
// anyone the API keys admit, or only an admin key (front_door.h).
enum class Access { Open, Api, Admin };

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
  Body body = Body::None;
  // The media types a body may have: application/json, and for the uploads
  // application/x-tar besides; empty for Body::None.
  std::vector<std::string> body_media_types;
  // Its body may be a tar archive (application/x-tar is one of its media types).
  bool accepts_archive() const;
  // The JSON body's schema; for an MCP tool without a body, the arguments it
  // takes (none); null otherwise.
  nlohmann::json request_schema;
  std::vector<SuccessReply> replies;  // what it answers on success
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
  // The router refers to its operations: a catalog stays where it is built.
  Catalog(const Catalog&) = delete;
  Catalog& operator=(const Catalog&) = delete;

  const std::vector<Operation>& operations() const { return operations_; }
  // The MCP tool named `name`, or null.
  const Operation* mcp_tool(const std::string& name) const;
  // GET /v1/tools: the symbolic tools in the OpenAI function-calling format.
  nlohmann::json tool_definitions() const;

 private:
  std::vector<Operation> operations_;
};

}  // namespace graft::server
