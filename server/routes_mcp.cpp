// POST /mcp: the Model Context Protocol over its Streamable HTTP transport
// (JSON-RPC 2.0; protocol 2025-06-18, 2025-03-26 accepted in negotiation;
// batches, which 2025-06-18 removed, are refused for both).
// Each tool is one of the catalog's operations (operations.h), handed over by
// the catalog as an McpTool (routes.h), whose handler is called directly with
// the tool's arguments: validation, limits and errors
// are exactly the REST route's. The front door has already
// checked /mcp's Host and key (front_door.h), as it does for every route; the
// request id goes along, for the model call of the answer tool.
// No session state is kept (scenes do not change under a client), so no
// Mcp-Session-Id is issued, and there is no server-initiated stream: GET /mcp
// is 405, as the transport allows.
#include <algorithm>
#include <array>

#include "common/json_input.h"
#include "request_id.h"
#include "routes.h"

namespace graft::server {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 2> kProtocolVersions = {"2025-06-18", "2025-03-26"};  // newest first
// JSON-RPC 2.0 error codes.
constexpr int kParseError = -32700, kInvalidRequest = -32600, kMethodNotFound = -32601, kInvalidParams = -32602;

bool supported_version(const std::string& version) {
  return std::find(kProtocolVersions.begin(), kProtocolVersions.end(), version) != kProtocolVersions.end();
}

// A JSON-RPC error object, thrown while handling one message.
struct RpcError {
  int code;
  std::string message;
};

// `object[key]` when it is a string; empty when absent or of another type
// (json::value would throw on a number, answering a 400 outside JSON-RPC).
std::string string_member(const json& object, const char* key) {
  if (!object.is_object()) return "";
  const auto found = object.find(key);
  return found != object.end() && found->is_string() ? found->get<std::string>() : "";
}

json rpc_error(const json& id, int code, const std::string& message) {
  return {{"jsonrpc", kJsonRpcVersion}, {"id", id}, {"error", {{"code", code}, {"message", message}}}};
}

json tool_listing(const std::vector<McpTool>& tools) {
  json listed = json::array();
  for (const McpTool& tool : tools) {
    listed.push_back({{"name", tool.name}, {"description", tool.description}, {"inputSchema", tool.input_schema}});
  }
  return {{"tools", std::move(listed)}};
}

// Runs `tool`: its reply, or the reply the REST route would have sent for the
// error it threw (the one error shape, with its status).
OperationReply run(const McpTool& tool, const OperationCall& call) {
  try {
    return tool.handler(call);
  } catch (...) {
    // The error as REST answers it: the one mapper writes the one shape.
    ErrorReply error = exception_reply(std::current_exception(), call.request_id());
    return OperationReply::json(std::move(error.body), error.status);
  }
}

json initialize_result(const json& params) {
  const std::string asked = string_member(params, "protocolVersion");
  return {{"protocolVersion", supported_version(asked) ? asked : kProtocolVersions[0]},
          {"capabilities", {{"tools", {{"listChanged", false}}}}},
          {"serverInfo", {{"name", "graft-server"}, {"title", "GraFT server"}, {"version", "0.1.0"}}},
          {"instructions",
           "3D spatial reasoning over scene graphs. Start with list_scenes; every other tool takes a scene_id. "
           "Metric questions: count, size, distance, proximity, room. Directions and routes: the bev_ tools "
           "(an image with its key). What the camera saw: rank_frames, appearance_order. Or ask answer."}};
}

class McpEndpoint {
 public:
  McpEndpoint(const ServerContext& context, std::shared_ptr<const std::vector<McpTool>> tools)
      : context_(context), tools_(std::move(tools)) {}

  OperationReply handle(const httplib::Request& http) const {
    const std::string version = http.get_header_value("MCP-Protocol-Version");
    if (!version.empty() && !supported_version(version)) {
      return OperationReply::json(
          rpc_error(nullptr, kInvalidRequest, "unsupported MCP-Protocol-Version '" + version + "'"), 400);
    }
    json message;
    try {
      message = json_input::parse(http.body, context_.config.limits.request_json);
    } catch (const json_input::InputError& e) {
      return OperationReply::json(rpc_error(nullptr, kParseError, std::string("parse error: ") + e.what()), 400);
    }
    // Batches left JSON-RPC-over-MCP in 2025-06-18; refusing them keeps one
    // HTTP request the price of one message, whatever the array would hold.
    if (message.is_array()) {
      return OperationReply::json(
          rpc_error(nullptr, kInvalidRequest,
                    "JSON-RPC batches are not accepted (MCP 2025-06-18): send one message per request"),
          400);
    }
    std::optional<json> reply = answer(message, http);
    if (!reply) return OperationReply::empty(202);  // a notification or a response
    return OperationReply::json(std::move(*reply));
  }

 private:
  // The reply to one message; nothing for a notification or a response.
  std::optional<json> answer(const json& message, const httplib::Request& http) const {
    if (string_member(message, "jsonrpc") != kJsonRpcVersion) {
      return rpc_error(nullptr, kInvalidRequest, "not a JSON-RPC " + std::string(kJsonRpcVersion) + " message");
    }
    const bool has_id = message.contains("id");
    const json id = has_id ? message["id"] : json(nullptr);
    if (has_id && !id.is_string() && !id.is_number_integer()) {
      return rpc_error(nullptr, kInvalidRequest, "id must be a string or an integer");
    }
    if (!message.contains("method")) return std::nullopt;  // a response to nothing we asked
    if (!message["method"].is_string()) return rpc_error(id, kInvalidRequest, "method must be a string");
    const std::string method = message["method"];
    if (!has_id) return std::nullopt;  // notifications/initialized and the like need no answer
    const json params = message.value("params", json::object());
    try {
      return json{{"jsonrpc", kJsonRpcVersion}, {"id", id}, {"result", result_of(method, params, http)}};
    } catch (const RpcError& e) {
      return rpc_error(id, e.code, e.message);
    }
  }

  json result_of(const std::string& method, const json& params, const httplib::Request& http) const {
    if (method == "initialize") return initialize_result(params);
    if (method == "ping") return json::object();
    if (method == "tools/list") return tool_listing(*tools_);
    if (method == "tools/call") return call_tool(params, http);
    throw RpcError{kMethodNotFound, "method '" + method + "' is not offered (tools only)"};
  }

  json call_tool(const json& params, const httplib::Request& http) const {
    if (!params.is_object() || !params.contains("name") || !params["name"].is_string()) {
      throw RpcError{kInvalidParams, "tools/call needs params.name, a string"};
    }
    const std::string name = params["name"];
    const auto tool =
        std::find_if(tools_->begin(), tools_->end(), [&name](const McpTool& t) { return t.name == name; });
    if (tool == tools_->end()) throw RpcError{kInvalidParams, "unknown tool '" + name + "'"};
    json arguments = params.value("arguments", json::object());
    if (!arguments.is_object()) throw RpcError{kInvalidParams, "params.arguments must be an object"};

    // The path's scene_id comes from the arguments; the rest of the path is the tool's own.
    OperationCall::Params path_params = tool->fixed_params;
    if (tool->scene_in_path) {
      const json scene_id = arguments.value("scene_id", json(nullptr));
      if (!scene_id.is_string() || scene_id.get<std::string>().empty() ||
          scene_id.get<std::string>().find('/') != std::string::npos) {
        return tool_error("scene_id: give the id of a loaded scene (list_scenes names them)");
      }
      path_params.emplace_back("scene_id", scene_id.get<std::string>());
      arguments.erase("scene_id");
    }
    if (!tool->takes_body && !arguments.empty()) return tool_error("unexpected arguments: " + arguments.dump());
    const OperationCall call(std::move(path_params), std::move(arguments), http.get_header_value(request_id::kHeader));
    return tool_result(*tool, run(*tool, call));
  }

  // A tool's failure is its result, for the model to read (not a protocol error).
  static json tool_error(const std::string& message) {
    return {{"content", json::array({{{"type", "text"}, {"text", message}}})}, {"isError", true}};
  }

  static json tool_result(const McpTool& tool, OperationReply reply) {
    json& body = reply.body;
    if (reply.status >= 400) {
      const bool shaped = body.is_object() && body.contains("error") && body["error"].is_object();
      const std::string message = shaped ? body["error"].value("message", "") : body.dump();
      json error = tool_error(std::to_string(reply.status) + " " + message);
      if (shaped) error["structuredContent"] = std::move(body);
      return error;
    }
    json content = json::array();
    if (tool.image_reply && body.is_object() && body.contains("image")) {
      content.push_back({{"type", "image"},
                         {"data", body["image"].value("base64", "")},
                         {"mimeType", body["image"].value("media_type", "image/png")}});
      body["image"].erase("base64");  // the picture travels once, as the image content
    }
    // As the REST reply's bytes: invalid UTF-8 (none is expected) replaced, not thrown.
    content.push_back({{"type", "text"}, {"text", body.dump(-1, ' ', false, json::error_handler_t::replace)}});
    json result = {{"content", std::move(content)}, {"isError", false}};
    if (body.is_object()) result["structuredContent"] = std::move(body);
    return result;
  }

  const ServerContext& context_;
  const std::shared_ptr<const std::vector<McpTool>> tools_;  // filled by the catalog before the server starts
};
}  // namespace

OperationHandler handlers::mcp(const ServerContext& context, std::shared_ptr<const std::vector<McpTool>> tools) {
  auto endpoint = std::make_shared<const McpEndpoint>(context, std::move(tools));
  return [endpoint](const OperationCall& call) { return endpoint->handle(call.http()); };
}

}  // namespace graft::server
