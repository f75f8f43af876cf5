#include "mcp_tools.h"

#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::server {
namespace {

using nlohmann::json;

json strings(const std::string& description, bool at_least_one = false) {
  json schema = {{"type", "array"}, {"items", {{"type", "string"}, {"minLength", 1}}}, {"description", description}};
  if (at_least_one) schema["minItems"] = 1;
  return schema;
}

json canvas_side(const std::string& which) {
  return {{"type", "integer"}, {"minimum", 128}, {"description", "Canvas " + which + " in pixels (default 640 x 480)."}};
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
            {"dedup_window", {{"type", "integer"}, {"minimum", 0}}},
            {"visibility_threshold", {{"type", "number"}, {"minimum", 0}}},
            {"k", {{"type", "integer"}, {"minimum", 1}}}}}};
}

// `schema` with the scene_id the REST route takes in its path, required and first.
json with_scene_id(json schema) {
  json properties = {{"scene_id", wire::string_property("The scene, as list_scenes names it.")}};
  for (auto& [key, value] : schema["properties"].items()) properties[key] = value;
  json required = {"scene_id"};
  for (const auto& r : schema["required"]) required.push_back(r);
  schema["properties"] = std::move(properties);
  schema["required"] = std::move(required);
  return schema;
}

std::vector<McpTool> build() {
  std::vector<McpTool> out;
  out.push_back({"list_scenes", "The loaded scenes (id, format, dataset, object, room and frame counts) and files that failed.",
                 wire::object_schema(json::object(), json::array()), "GET", "/v1/scenes", "listScenes"});
  out.push_back({"describe_scene", "One scene: its rooms, and its classes with counts and instance ids.",
                 with_scene_id(wire::object_schema(json::object(), json::array())), "GET", "/v1/scenes/{scene_id}",
                 "getScene"});
  for (const json& definition : wire::tool_definitions()) {
    const json& function = definition["function"];
    const std::string name = function["name"];
    std::string operation = "run" + name;
    operation[3] = static_cast<char>(std::toupper(static_cast<unsigned char>(operation[3])));
    out.push_back({name, function["description"], with_scene_id(function["parameters"]), "POST",
                   "/v1/scenes/{scene_id}/tools/" + name, operation});
  }
  out.push_back(
      {"bev_relative_direction",
       "A heading-aligned bird's-eye view for 'standing by A, facing B, where is C?': the PNG (the observer at "
       "the centre, facing up), its key, and the direction read from the geometry.",
       with_scene_id(wire::object_schema({{"standing", wire::string_property("Where the observer stands (class or object id).")},
                                    {"facing", wire::string_property("What the observer faces.")},
                                    {"target", wire::string_property("The object asked about.")},
                                    {"classes", strings("Further classes to draw.")},
                                    {"width", canvas_side("width")},
                                    {"height", canvas_side("height")}},
                                   {"standing", "facing", "target"})),
       "POST", "/v1/scenes/{scene_id}/bev/relative-direction", "renderRelativeDirectionBev", true});
  out.push_back(
      {"bev_route",
       "A route bird's-eye view: start, heading, numbered landmarks in walking order and the target, with the "
       "turn at each landmark read from the geometry.",
       with_scene_id(wire::object_schema({{"start", wire::string_property("Where the walk begins.")},
                                    {"facing", wire::string_property("What the walker faces (or has at its back).")},
                                    {"facing_mode", {{"type", "string"}, {"enum", {"toward", "back_to"}}}},
                                    {"waypoints", strings("Landmarks in walking order.")},
                                    {"target", wire::string_property("Where the walk ends.")},
                                    {"width", canvas_side("width")},
                                    {"height", canvas_side("height")}},
                                   {"start", "facing", "target"})),
       "POST", "/v1/scenes/{scene_id}/bev/route", "renderRouteBev", true});
  out.push_back({"rank_frames",
                 "The scene's posed frames that best show the objects (by the geometric visibility score), each "
                 "with every score term; give exactly one of classes and object_ids.",
                 with_scene_id(wire::object_schema({{"classes", strings("Classes whose instances are the targets.")},
                                              {"object_ids", strings("Objects that are the targets.")},
                                              {"k", {{"type", "integer"}, {"minimum", 1}}},
                                              {"params", ego_params()}},
                                             json::array())),
                 "POST", "/v1/scenes/{scene_id}/frames/rank", "rankFrames"});
  out.push_back({"appearance_order", "The order in which the classes first appear along the camera's walk.",
                 with_scene_id(wire::object_schema({{"classes", strings("The classes to order.", true)},
                                              {"params", ego_params()}},
                                             {"classes"})),
                 "POST", "/v1/scenes/{scene_id}/appearance-order", "appearanceOrder"});
  out.push_back(
      {"answer",
       "A spatial question about the scene answered end to end: routed to one module (tools, BEV or frames), "
       "answered by the deterministic rules or the configured model, with the evidence.",
       wire::object_schema({{"scene_id", wire::string_property("The scene, as list_scenes names it.")},
                      {"question", wire::string_property("The question.")},
                      {"options", {{"type", "array"}, {"maxItems", 26}, {"items", {{"type", "string"}, {"minLength", 1}}}}},
                      {"backbone", {{"type", "string"}, {"enum", {"rules", "mllm"}}}},
                      {"routing", {{"type", "string"}, {"enum", {"rules", "model"}}}},
                      {"method", {{"type", "string"}, {"enum", {"graft", "serialized_graph", "video", "tools", "bev", "ego"}}}},
                      {"k", {{"type", "integer"}, {"minimum", 1}, {"maximum", 32}}},
                      {"include_evidence", {{"type", "boolean"}}}},
                     {"scene_id", "question"}),
       "POST", "/v1/answer", "answerQuestion"});
  return out;
}

}  // namespace

const std::vector<McpTool>& mcp_tools() {
  static const std::vector<McpTool> tools = build();
  return tools;
}

}  // namespace graft::server
