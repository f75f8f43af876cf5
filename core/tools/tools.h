// The paper's five symbolic tools (count, size, distance, proximity, room):
// pure functions of a scene and their arguments. Each returns numbers plus the
// instances it used. Bad arguments throw graft::Error (400/404).
#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "scene/scene.h"

namespace graft::tools {

struct ClassCount {
  std::string label;
  int count = 0;
  std::vector<std::string> instance_ids;
};
struct CountResult {
  std::vector<ClassCount> classes;  // one entry when a class was asked for
};
CountResult count(const scene::Scene& scene, const std::optional<std::string>& class_name);

struct SizeResult {
  std::string object_id;
  std::string label;
  double width = 0, depth = 0, height = 0;  // box extents, metres
  double longest = 0;
};
// `name_or_id`: a class with exactly one instance, or an object id.
SizeResult size(const scene::Scene& scene, const std::string& name_or_id);

struct DistanceResult {
  std::string class_a, class_b;  // as asked
  double distance = 0;  // metres, surface to surface, 0 on overlap
  std::string object_a, object_b;
  geometry::Vec3 point_a, point_b;
};
DistanceResult distance(const scene::Scene& scene, const std::string& class_a,
                        const std::string& class_b);

struct ProximityEntry {
  std::string candidate;  // the class as asked
  DistanceResult closest;
};
struct ProximityResult {
  std::string anchor;
  std::vector<ProximityEntry> ranking;  // nearest first
  std::string nearest, farthest;
};
ProximityResult proximity(const scene::Scene& scene, const std::string& anchor,
                          const std::vector<std::string>& candidates);

struct RoomMeasure {
  std::string room_id;
  std::string label;
  double width = 0, depth = 0, height = 0;
  double floor_area = 0;
  std::string area_source;  // "given", "polygon" or "box"
};
struct RoomResult {
  std::vector<RoomMeasure> rooms;
  double total_floor_area = 0;
};
RoomResult room(const scene::Scene& scene, const std::optional<std::string>& room_id);

// One call of a tool with its arguments, as the rules router builds it or a
// model's function call is read into it (wire::read_tool_call).
struct CountCall {
  std::optional<std::string> class_name;  // every class when absent
};
struct SizeCall {
  std::optional<std::string> class_name, object_id;  // exactly one of the two
};
struct DistanceCall {
  std::string class_a, class_b;
};
struct ProximityCall {
  std::string anchor;
  std::vector<std::string> candidates;
};
struct RoomCall {
  std::optional<std::string> room_id;  // every room when absent
};
using ToolCall = std::variant<CountCall, SizeCall, DistanceCall, ProximityCall, RoomCall>;

// "count", "size", "distance", "proximity", "room".
const char* tool_name(const ToolCall& call);

// One tool's result, as the tool returned it (wire::to_json is its view).
using ToolResult = std::variant<CountResult, SizeResult, DistanceResult, ProximityResult, RoomResult>;

// Runs a call. An empty name, or a size call naming both or neither of a
// class and an object id, is BadArgument naming the tool and the argument
// (details "tool", "field"); an unknown object id is NotFound.
ToolResult run(const scene::Scene& scene, const ToolCall& call);

}  // namespace graft::tools
