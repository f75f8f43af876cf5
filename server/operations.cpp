// The catalog's table.
#include "operations.h"
#include "wire/wire.h"

#include <algorithm>
#include <cctype>

#include "answer_fields.h"
#include "bev/bev.h"
#include "query/query.h"
#include "routes.h"
#include "tools/tools.h"

namespace graft::server {
namespace {

using nlohmann::json;

const std::string kSceneIdSlot = "{scene_id}";
// The symbolic tools' shared route; each tool fixes its {tool}.
const std::string kToolsPath = "/v1/scenes/{scene_id}/tools/{tool}";

// ----------------------------------------------------------- the schemas --

json strings(const std::string& description, bool at_least_one = false) {
  json schema = {{"type", "array"}, {"items", {{"type", "string"}, {"minLength", 1}}}, {"description", description}};
  if (at_least_one) schema["minItems"] = 1;
  return schema;
}

// A canvas side: at least the renderer's minimum, at most the config's
// maximum (bev.max_width, bev.max_height), the config's size by default.
json canvas_side(const std::string& which, int maximum, int fallback) {
  return {{"type", "integer"},
          {"minimum", bev::kMinCanvasSide},
          {"maximum", maximum},
          {"description", "Canvas " + which + " in pixels (default " + std::to_string(fallback) + ")."}};
}

json ego_params() {
  return {{"type", "object"},
          {"additionalProperties", false},
          {"description", "Overrides of the egocentric defaults (paper Table A1)."},
          {"properties",
           {{"d_min", {{"type", "number"}, {"minimum", 0}}},
            {"d_max", {{"type", "number"}}},
            {"cos_tau", {{"type", "number"}, {"minimum", -1}, {"maximum", 1}}},
            {"min_corners", {{"type", "integer"}, {"minimum", 0}, {"maximum", 8}}},
            {"dedup_window", {{"type", "integer"}, {"minimum", 0}, {"maximum", wire::kMaxEgoCount}}},
            {"visibility_threshold", {{"type", "number"}, {"minimum", 0}}},
            {"k", {{"type", "integer"}, {"minimum", 1}, {"maximum", wire::kMaxEgoCount}}}}}};
}

json no_arguments() { return wire::object_schema(json::object(), json::array()); }

json scene_id_property() { return wire::string_property("The scene, as list_scenes names it."); }

json relative_direction_schema(const bev::Settings& bev) {
  return wire::object_schema({{"standing", wire::string_property("Where the observer stands (class or object id).")},
                               {"facing", wire::string_property("What the observer faces.")},
                               {"target", wire::string_property("The object asked about.")},
                               {"classes", strings("Further classes to draw.")},
                               {"width", canvas_side("width", bev.limits.max_width, bev.canvas.width)},
                               {"height", canvas_side("height", bev.limits.max_height, bev.canvas.height)}},
                              {"standing", "facing", "target"});
}

json route_schema(const bev::Settings& bev) {
  return wire::object_schema({{"start", wire::string_property("Where the walk begins.")},
                               {"facing", wire::string_property("What the walker faces (or has at its back).")},
                               {"facing_mode", {{"type", "string"}, {"enum", {"toward", "back_to"}}}},
                               {"waypoints", strings("Landmarks in walking order.")},
                               {"target", wire::string_property("Where the walk ends.")},
                               {"width", canvas_side("width", bev.limits.max_width, bev.canvas.width)},
                               {"height", canvas_side("height", bev.limits.max_height, bev.canvas.height)}},
                              {"start", "facing", "target"});
}

json rank_frames_schema() {
  return wire::object_schema({{"classes", strings("Classes whose instances are the targets.")},
                               {"object_ids", strings("Objects that are the targets.")},
                               {"k", {{"type", "integer"}, {"minimum", 1}, {"maximum", wire::kMaxRequestedFrames}}},
                               {"params", ego_params()}},
                              json::array());
}

json appearance_order_schema() {
  return wire::object_schema({{"classes", strings("The classes to order.", true)}, {"params", ego_params()}},
                              {"classes"});
}

// The answer request's limits are the config's (answer.max_k) and the
// question parser's (one option per letter).
json answer_schema(const Config& config) {
  return wire::object_schema(
      {{"scene_id", scene_id_property()},
       {"question", wire::string_property("The question.")},
       {"options",
        {{"type", "array"}, {"maxItems", query::kMaxOptions}, {"items", {{"type", "string"}, {"minLength", 1}}}}},
       {"backbone", {{"type", "string"}, {"enum", {"rules", "mllm"}}}},
       {"routing", {{"type", "string"}, {"enum", {"rules", "model"}}}},
       {"method", {{"type", "string"}, {"enum", {"graft", "serialized_graph", "video", "tools", "bev", "ego"}}}},
       {"k", {{"type", "integer"}, {"minimum", 1}, {"maximum", config.answer.max_k}}},
       {"include_evidence", {{"type", "boolean"}}}},
      {"scene_id", "question"});
}

// The chat request's `graft` member: the answer request's members besides
// the scene and the question, as the one answer-fields reader reads them.
json answer_fields_schema(const Config& config) {
  const json answer = answer_schema(config);
  json properties = json::object();
  for (const std::string_view name : answer_field_names()) {
    properties[std::string(name)] = answer.at("properties").at(std::string(name));
  }
  return wire::object_schema(std::move(properties), json::array());
}

// A JSON-RPC message (POST /mcp): a request, a notification or a response.
json json_rpc_message_schema() {
  return {{"type", "object"},
          {"required", {"jsonrpc"}},
          {"properties",
           {{"jsonrpc", {{"const", kJsonRpcVersion}}},
            {"id", {{"type", {"string", "integer"}}}},
            {"method", {{"type", "string"}}},
            {"params", {{"type", "object"}}}}}};
}

// A scene document, in any of the formats the loader detects by content (all objects).
json scene_document_schema() {
  return {{"type", "object"},
          {"description", "A scene document (graft.scene/1, VSI-Bench meta with one scene, or Spark-DSG JSON)."}};
}

// Frames to append: each is a frame of the scene format (scene.schema.json).
json frames_upload_schema() {
  return wire::object_schema({{"frames", {{"type", "array"}, {"minItems", 1}, {"items", {{"type", "object"}}}}}},
                             {"frames"});
}

// ------------------------------------------------------------ the table --

const std::string kJson = "application/json";
const std::string kTar = "application/x-tar";

SuccessReply json_reply(std::string schema, int status = 200) { return {status, kJson, std::move(schema)}; }
SuccessReply bytes_reply(std::string media_type) { return {200, std::move(media_type), ""}; }

Operation rest_only(std::string name, std::string operation_id, std::string method, std::string path,
                    OperationHandler handler, std::vector<SuccessReply> replies, Access access = Access::Api) {
  Operation op;
  op.name = std::move(name);
  op.operation_id = std::move(operation_id);
  op.method = std::move(method);
  op.path = std::move(path);
  op.handler = std::move(handler);
  op.replies = std::move(replies);
  op.access = access;
  return op;
}

// `op` with a body: JSON of `schema`, and the other media types listed.
Operation with_body(Operation op, Body body, json schema, std::vector<std::string> media_types = {kJson}) {
  op.body = body;
  op.request_schema = std::move(schema);
  op.body_media_types = std::move(media_types);
  return op;
}

// An MCP tool: a POST's arguments are its JSON body (`body` says whether one
// must be sent); the other methods take none besides the path's.
Operation tool(std::string name, std::string operation_id, std::string method, std::string path,
               OperationHandler handler, json request_schema, std::string description,
               std::vector<SuccessReply> replies, Body body = Body::Required) {
  const bool posted = method == "POST";
  Operation op = rest_only(std::move(name), std::move(operation_id), std::move(method), std::move(path),
                           std::move(handler), std::move(replies));
  if (posted) {
    op.body = body;
    op.body_media_types = {kJson};
  }
  op.request_schema = std::move(request_schema);
  op.mcp_tool = true;
  op.description = std::move(description);
  return op;
}

enum class Reply { Json, Image };

// `op`, which the model may route a question to as `function`.
Operation routed(Operation op, std::string function, Reply reply = Reply::Json) {
  op.routing_function = std::move(function);
  op.image_reply = reply == Reply::Image;
  return op;
}

// "Count" for "count": the tool operations' names in openapi.yaml are made from it.
std::string capitalized(const std::string& name) {
  std::string out = name;
  out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

// count and room answer an empty body ({}) for every class and every room;
// the other tools need an argument (size one of class and object_id).
bool answers_without_arguments(const std::string& tool) { return tool == "count" || tool == "room"; }

// "runCount" for "count": the tool operations' ids in openapi.yaml.
std::string tool_operation_id(const std::string& name) { return "run" + capitalized(name); }

// "CountCall" for "count": the tool's reply, a ToolCall with its result, in openapi.yaml.
std::string tool_reply_schema(const std::string& name) { return capitalized(name) + "Call"; }

// The embedded files' ids in openapi.yaml: the page, its files, the API description.
std::string file_operation_id(std::string_view url) {
  if (url == "/") return "getInspector";
  if (url == "/openapi.yaml") return "getOpenApi";
  return "getInspectorFile";
}

// A media type without its parameters ("text/html" for "text/html; charset=utf-8").
std::string bare_media_type(const std::string& media_type) { return media_type.substr(0, media_type.find(';')); }

}  // namespace

// ------------------------------------------------------------ operations --

bool Operation::accepts_archive() const {
  return std::find(body_media_types.begin(), body_media_types.end(), kTar) != body_media_types.end();
}

std::string Operation::documented_path() const {
  std::string out = path;
  for (const auto& [name, value] : fixed_params) {
    const std::string slot = "{" + name + "}";
    if (const auto at = out.find(slot); at != std::string::npos) out.replace(at, slot.size(), value);
  }
  return out;
}

json Operation::mcp_input_schema() const {
  if (path.find(kSceneIdSlot) == std::string::npos) return request_schema;
  json schema = request_schema;
  json properties = {{"scene_id", scene_id_property()}};
  for (auto& [key, value] : schema["properties"].items()) properties[key] = value;
  json required = {"scene_id"};
  for (const auto& r : schema["required"]) required.push_back(r);
  schema["properties"] = std::move(properties);
  schema["required"] = std::move(required);
  return schema;
}

Catalog::Catalog(const ServerContext& context) {
  namespace h = handlers;
  auto& ops = operations_;
  Operation health =
      rest_only("health", "getHealth", "GET", "/health", h::health(), {json_reply("Health")}, Access::Open);
  health.checks_host = false;
  Operation ready =
      rest_only("ready", "getReady", "GET", "/ready", h::ready(context), {json_reply("Ready")}, Access::Open);
  ready.checks_host = false;
  ops.push_back(std::move(health));
  ops.push_back(std::move(ready));

  ops.push_back(tool("list_scenes", "listScenes", "GET", "/v1/scenes", h::list_scenes(context), no_arguments(),
                     "The loaded scenes (id, format, dataset, object, room and frame counts) and files that failed.",
                     {json_reply("SceneList")}));
  ops.push_back(tool("describe_scene", "getScene", "GET", "/v1/scenes/{scene_id}", h::describe_scene(context),
                     no_arguments(), "One scene: its rooms, and its classes with counts and instance ids.",
                     {json_reply("SceneDetail")}));
  ops.push_back(rest_only("scene_graph", "getSceneGraph", "GET", "/v1/scenes/{scene_id}/graph",
                          h::scene_graph(context), {json_reply("./scene.schema.json")}));

  // /v1/tools lists the symbolic tools below; its body is filled once they are.
  auto definitions = std::make_shared<json>();
  ops.push_back(rest_only("list_tools", "listTools", "GET", "/v1/tools", h::list_tools(definitions),
                          {json_reply("ToolDefinitions")}));
  const OperationHandler run_tool = h::run_tool(context);
  for (const json& definition : wire::tool_definitions()) {
    const json& function = definition["function"];
    const std::string name = function["name"];
    const Body body = answers_without_arguments(name) ? Body::Optional : Body::Required;
    Operation op = routed(tool(name, tool_operation_id(name), "POST", kToolsPath, run_tool, function["parameters"],
                               function["description"], {json_reply(tool_reply_schema(name))}, body),
                          name);
    op.fixed_params = {{"tool", name}};
    ops.push_back(std::move(op));
  }

  // The BEV operations answer the PNG alone to a client that accepts only it.
  ops.push_back(routed(
      tool("bev_relative_direction", "renderRelativeDirectionBev", "POST",
           "/v1/scenes/{scene_id}/bev/relative-direction", h::bev_relative_direction(context),
           relative_direction_schema(context.config.bev),
           "A heading-aligned bird's-eye view for 'standing by A, facing B, where is C?': the PNG (the observer at "
           "the centre, facing up), its key, and the direction read from the geometry.",
           {json_reply("BevRelativeDirectionResult"), bytes_reply("image/png")}),
      "bev_relative_direction", Reply::Image));
  ops.push_back(routed(tool("bev_route", "renderRouteBev", "POST", "/v1/scenes/{scene_id}/bev/route",
                            h::bev_route(context), route_schema(context.config.bev),
                            "A route bird's-eye view: start, heading, numbered landmarks in walking order and the "
                            "target, with the turn at each landmark read from the geometry.",
                            {json_reply("BevRouteResult"), bytes_reply("image/png")}),
                       "bev_route", Reply::Image));

  ops.push_back(rest_only("list_frames", "listFrames", "GET", "/v1/scenes/{scene_id}/frames",
                          h::list_frames(context), {json_reply("FramePage")}));
  // A frame's image as its file is: the types ego's image reader serves.
  std::vector<SuccessReply> frame_images;
  for (const std::string& type : ego::frame_image_types()) frame_images.push_back(bytes_reply(type));
  ops.push_back(rest_only("frame_image", "getFrameImage", "GET", "/v1/scenes/{scene_id}/frames/{index}/image",
                          h::frame_image(context), std::move(frame_images)));
  // Neither classes nor object_ids is required alone, but one of them is: an empty body is refused.
  ops.push_back(routed(tool("rank_frames", "rankFrames", "POST", "/v1/scenes/{scene_id}/frames/rank",
                            h::rank_frames(context), rank_frames_schema(),
                            "The scene's posed frames that best show the objects (by the geometric visibility "
                            "score), each with every score term; give exactly one of classes and object_ids.",
                            {json_reply("FrameRanking")}),
                       "ego_frames"));
  ops.push_back(routed(tool("appearance_order", "appearanceOrder", "POST", "/v1/scenes/{scene_id}/appearance-order",
                            h::appearance_order(context), appearance_order_schema(),
                            "The order in which the classes first appear along the camera's walk.",
                            {json_reply("AppearanceOrder")}),
                       "appearance_order"));

  const auto orchestrator = h::make_orchestrator(context);
  ops.push_back(tool("answer", "answerQuestion", "POST", "/v1/answer", h::answer(context, orchestrator),
                     answer_schema(context.config),
                     "A spatial question about the scene answered end to end: routed to one module (tools, BEV or "
                     "frames), answered by the deterministic rules or the configured model, with the evidence.",
                     {json_reply("AnswerResult")}));
  ops.push_back(rest_only("list_models", "listModels", "GET", "/v1/models", h::list_models(context),
                          {json_reply("ModelList")}));
  // The SDKs send the whole name ("graft/apartment") as the last segment,
  // escaped or not: both arrive here with the slash decoded.
  ops.push_back(rest_only("get_model", "getModel", "GET", "/v1/models/graft/{scene_id}", h::get_model(context),
                          {json_reply("Model")}));
  // `stream: true` answers server-sent events.
  ops.push_back(with_body(rest_only("chat_completions", "createChatCompletion", "POST", "/v1/chat/completions",
                                    h::chat_completions(context, orchestrator),
                                    {json_reply("ChatCompletion"), bytes_reply("text/event-stream")}),
                          Body::Required, chat_request_schema(answer_fields_schema(context.config))));

  ops.push_back(
      rest_only("metrics", "getMetrics", "GET", "/metrics", h::metrics(context), {bytes_reply("text/plain")}));
  for (const EmbeddedAsset& asset : embedded_assets()) {
    ops.push_back(rest_only("file " + std::string(asset.url), file_operation_id(asset.url), "GET",
                            std::string(asset.url), h::embedded_file(asset, context.config),
                            {bytes_reply(bare_media_type(embedded_media_type(asset.file_name)))}, Access::Open));
  }
  // POST /mcp offers the MCP tools: handed over once they are all listed. A
  // notification or a response is answered 202 without a body.
  auto mcp_tools = std::make_shared<std::vector<McpTool>>();
  ops.push_back(with_body(rest_only("mcp", "mcp", "POST", "/mcp", h::mcp(context, mcp_tools),
                                    {json_reply("JsonRpcReply"), SuccessReply{202, "", ""}}),
                          Body::Required, json_rpc_message_schema()));

  // The uploads: a JSON document, or a tar archive of a folder format (the
  // front door lets archives through to the admin operations only).
  ops.push_back(with_body(rest_only("put_scene", "putScene", "PUT", "/v1/scenes/{scene_id}",
                                    h::put_scene(context),
                                    {json_reply("SceneWritten"), json_reply("SceneWritten", 201)}, Access::Admin),
                          Body::Required, scene_document_schema(), {kJson, kTar}));
  ops.push_back(with_body(rest_only("append_frames", "appendFrames", "POST", "/v1/scenes/{scene_id}/frames",
                                    h::append_frames(context), {json_reply("SceneWritten")}, Access::Admin),
                          Body::Required, frames_upload_schema(), {kJson, kTar}));
  ops.push_back(rest_only("delete_scene", "deleteScene", "DELETE", "/v1/scenes/{scene_id}", h::delete_scene(context),
                          {json_reply("SceneDeleted")}, Access::Admin));
  ops.push_back(rest_only("reload_scenes", "reloadScenes", "POST", "/v1/admin/reload", h::reload_scenes(context),
                          {json_reply("ReloadReport")}, Access::Admin));

  *definitions = tool_definitions();
  for (const Operation& op : ops) {
    if (!op.mcp_tool) continue;
    mcp_tools->push_back({op.name, op.description, op.mcp_input_schema(), op.fixed_params,
                          op.path.find(kSceneIdSlot) != std::string::npos, op.body != Body::None, op.image_reply,
                          op.handler});
  }
}

const Operation* Catalog::mcp_tool(const std::string& name) const {
  for (const Operation& op : operations_)
    if (op.mcp_tool && op.name == name) return &op;
  return nullptr;
}

json Catalog::tool_definitions() const {
  json definitions = json::array();
  for (const Operation& op : operations_) {
    if (op.path != kToolsPath) continue;
    definitions.push_back({{"type", "function"},
                           {"function",
                            {{"name", op.name}, {"description", op.description}, {"parameters", op.request_schema}}}});
  }
  return definitions;
}

}  // namespace graft::server
