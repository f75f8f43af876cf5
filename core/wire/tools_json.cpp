// The five tools as OpenAI function definitions, and call_tool(), which checks
// JSON arguments against those same schemas before calling the tool (the schema
// a model is shown is the one its arguments are held to), and the results' JSON.
#include <functional>

#include "wire/wire.h"

namespace graft::wire {
namespace {

using tools::ClassCount;
using tools::CountResult;
using tools::DistanceResult;
using tools::ProximityEntry;
using tools::ProximityResult;
using tools::RoomMeasure;
using tools::RoomResult;
using tools::SizeResult;
using tools::ToolResult;

using nlohmann::json;

json point_json(const geometry::Vec3& p) { return json::array({p.x(), p.y(), p.z()}); }

json distance_json(const DistanceResult& d) {
  return {{"distance", d.distance},
          {"object_a", d.object_a},
          {"object_b", d.object_b},
          {"point_a", point_json(d.point_a)},
          {"point_b", point_json(d.point_b)}};
}

// Arguments already checked against the schema, so only absence needs care.
std::optional<std::string> optional_string(const json& args, const char* field) {
  if (!args.contains(field) || args[field].is_null()) return std::nullopt;
  return args[field].get<std::string>();
}

tools::ToolCall read_count(const json& args) { return tools::CountCall{optional_string(args, "class")}; }

tools::ToolCall read_size(const json& args) {
  return tools::SizeCall{optional_string(args, "class"), optional_string(args, "object_id")};
}

tools::ToolCall read_distance(const json& args) {
  return tools::DistanceCall{args["class_a"].get<std::string>(), args["class_b"].get<std::string>()};
}

tools::ToolCall read_proximity(const json& args) {
  return tools::ProximityCall{args["anchor"].get<std::string>(), args["candidates"].get<std::vector<std::string>>()};
}

tools::ToolCall read_room(const json& args) { return tools::RoomCall{optional_string(args, "room_id")}; }

json result_json(const CountResult& result) {
  json classes = json::array();
  for (const ClassCount& c : result.classes) {
    classes.push_back({{"label", c.label}, {"count", c.count}, {"instance_ids", c.instance_ids}});
  }
  return {{"classes", classes}};
}

json result_json(const SizeResult& s) {
  return {{"object_id", s.object_id}, {"label", s.label}, {"width", s.width},
          {"depth", s.depth},         {"height", s.height}, {"longest", s.longest}};
}

json result_json(const DistanceResult& d) {
  json result = distance_json(d);
  result["class_a"] = d.class_a;
  result["class_b"] = d.class_b;
  return result;
}

json result_json(const ProximityResult& p) {
  json ranking = json::array();
  for (const ProximityEntry& entry : p.ranking) {
    json item = distance_json(entry.closest);
    item["candidate"] = entry.candidate;
    ranking.push_back(item);
  }
  return {{"anchor", p.anchor}, {"ranking", ranking}, {"nearest", p.nearest}, {"farthest", p.farthest}};
}

json result_json(const RoomResult& r) {
  json rooms = json::array();
  for (const RoomMeasure& m : r.rooms) {
    rooms.push_back({{"room_id", m.room_id}, {"label", m.label}, {"width", m.width},
                     {"depth", m.depth}, {"height", m.height}, {"floor_area", m.floor_area},
                     {"area_source", m.area_source}});
  }
  return {{"rooms", rooms}, {"total_floor_area", r.total_floor_area}};
}

struct ToolSpec {
  std::string name;
  std::string description;
  json parameters;
  std::function<tools::ToolCall(const json&)> read;
};

const std::vector<ToolSpec>& specs() {
  static const std::vector<ToolSpec> table = {
      {"count",
       "Count object instances in the scene. Without 'class': every class with its instance "
       "count. With 'class': that class's count and instance ids.",
       object_schema({{"class", string_property("Object class, e.g. \"chair\" (case, plurals and "
                                                "common synonyms are folded).")}},
                     json::array()),
       read_count},
      {"size",
       "Size of one object from its 3D box: width, depth and height (box extents, metres) and "
       "the longest of them. Name a class that has a single instance, or an object id.",
       object_schema({{"class", string_property("Object class with exactly one instance.")},
                      {"object_id", string_property("Object id, e.g. from the count tool.")}},
                     json::array()),
       read_size},
      {"distance",
       "Surface-to-surface distance in metres between the 3D boxes of two objects: the exact "
       "minimum over all instance pairs of the two classes (0 when they touch or overlap), with "
       "the closest points and the instance ids.",
       object_schema({{"class_a", string_property("First object class (or object id).")},
                      {"class_b", string_property("Second object class (or object id).")}},
                     {"class_a", "class_b"}),
       read_distance},
      {"proximity",
       "Rank candidate classes by their closest surface-to-surface distance (metres) to an "
       "anchor object; returns the ranking with the nearest and the farthest candidate.",
       object_schema({{"anchor", string_property("Anchor object class (or object id).")},
                      {"candidates",
                       {{"type", "array"},
                        {"items", {{"type", "string"}, {"minLength", 1}}},
                        {"minItems", 1},
                        {"description", "Candidate object classes to rank."}}}},
                     {"anchor", "candidates"}),
       read_proximity},
      {"room",
       "Room measurements: width, depth, height (metres) and floor area (square metres). "
       "Without 'room_id': every room and their combined floor area.",
       object_schema({{"room_id", string_property("Room id; omit for all rooms.")}}, json::array()),
       read_room},
  };
  return table;
}

// Holds arguments to the subset of JSON Schema the definitions above use:
// an object of non-empty strings and arrays of them, required fields, no
// others. A null optional field counts as absent (some models send nulls).
// A refusal names the tool and carries the argument's JSON pointer.
void validate_arguments(const ToolSpec& spec, const json_input::Reader& args) {
  const json& properties = spec.parameters["properties"];
  try {
    for (const auto& [key, value] : args.members()) {
      if (properties.contains(key)) continue;
      std::string known;
      for (const auto& property : properties.items()) known += (known.empty() ? "" : ", ") + property.key();
      value.fail("is not an argument of this tool (its arguments: " +
                 (known.empty() ? std::string("none") : known) + ")");
    }
    for (const auto& required : spec.parameters["required"]) args.field(required.get<std::string>());
    for (const auto& [field, schema] : properties.items()) {
      const auto value = args.optional(field);
      if (!value) continue;
      if (schema["type"] == "string") {
        value->nonempty_string();
      } else if (schema["type"] == "array") {
        if (value->nonempty_strings().empty()) value->fail("must be a non-empty array of strings");
      }
    }
  } catch (const json_input::InputError& e) {
    throw Error(ErrorKind::BadArgument, "tool '" + spec.name + "': " + e.what(),
                {{"tool", spec.name}, {"field", e.where()}});
  }
}

}  // namespace

json string_property(const std::string& description) {
  return {{"type", "string"}, {"minLength", 1}, {"description", description}};
}

json object_schema(json properties, json required) {
  return {{"type", "object"},
          {"properties", std::move(properties)},
          {"required", std::move(required)},
          {"additionalProperties", false}};
}

const std::vector<std::string>& tool_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const ToolSpec& spec : specs()) out.push_back(spec.name);
    return out;
  }();
  return names;
}

json tool_definitions() {
  json definitions = json::array();
  for (const ToolSpec& spec : specs()) {
    definitions.push_back({{"type", "function"},
                           {"function",
                            {{"name", spec.name},
                             {"description", spec.description},
                             {"parameters", spec.parameters}}}});
  }
  return definitions;
}

tools::ToolCall read_tool_call(const std::string& tool, const json_input::Reader& arguments) {
  for (const ToolSpec& spec : specs()) {
    if (spec.name != tool) continue;
    validate_arguments(spec, arguments);
    return spec.read(arguments.value());
  }
  std::string names;
  for (const std::string& name : tool_names()) names += (names.empty() ? "" : ", ") + name;
  throw Error(ErrorKind::NotFound, "unknown tool '" + tool + "'; tools are " + names,
              {{"tool", tool}, {"tools", tool_names()}});
}

tools::ToolResult call_tool(const scene::Scene& scene, const std::string& tool, const json& arguments) {
  return tools::run(scene, read_tool_call(tool, json_input::Reader(arguments)));
}

json to_json(const tools::ToolResult& result) {
  return std::visit([](const auto& typed) { return result_json(typed); }, result);
}

json run_tool(const scene::Scene& scene, const std::string& tool, const json& arguments) {
  return to_json(call_tool(scene, tool, arguments));
}

}  // namespace graft::wire
