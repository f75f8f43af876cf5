// The tools the MCP endpoint offers: each one a REST operation of this server,
// with its input schema (scene_id added where the REST route takes it in the
// path) and the route it is dispatched to. The five symbolic tools take their
// schemas from core/tools' definitions (the ones /v1/tools serves and the
// tools validate with); the others mirror the request schemas in
// openapi/openapi.yaml, which a test compares them with.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace graft::server {

struct McpTool {
  std::string name;
  std::string description;
  nlohmann::json input_schema;
  std::string method;        // of the REST route: GET or POST
  std::string path;          // the route, "{scene_id}" filled from the arguments
  std::string operation_id;  // the route's operationId in openapi/openapi.yaml
  bool image_reply = false;  // the reply's image.base64 becomes MCP image content
};

const std::vector<McpTool>& mcp_tools();

}  // namespace graft::server
