#include "tools/tools.h"

#include <algorithm>
#include <map>

#include "tools/closest_pair.h"

namespace graft::tools {
namespace {

using scene::ObjectNode;
using scene::Scene;

// What a distance argument names: one object by id (as single_instance
// accepts), else every instance of a class (NotFound listing the classes).
std::vector<const ObjectNode*> resolve_instances(const Scene& scene, const std::string& name) {
  if (const ObjectNode* object = scene.find_object(name)) return {object};
  return scene.instances_of(name);
}

ClassCount class_count(const Scene& scene, const std::vector<const ObjectNode*>& instances) {
  ClassCount entry;
  entry.label = instances.front()->label;
  std::vector<std::string> keys;
  for (const ObjectNode* object : instances) {
    entry.instance_ids.push_back(object->id);
    if (std::find(keys.begin(), keys.end(), object->class_key) == keys.end()) {
      keys.push_back(object->class_key);
    }
  }
  // Declared counts win over boxes: VSI-Bench lists a few duplicate boxes.
  for (const std::string& key : keys) entry.count += scene.count_of(key);
  return entry;
}

}  // namespace

CountResult count(const Scene& scene, const std::optional<std::string>& class_name) {
  CountResult result;
  if (class_name) {
    // A synonym may join several spellings present in the scene: one total.
    result.classes.push_back(class_count(scene, scene.instances_of(*class_name)));
    return result;
  }
  for (const auto& [key, positions] : scene.class_index()) {
    std::vector<const ObjectNode*> instances;
    for (size_t i : positions) instances.push_back(&scene.objects()[i]);
    result.classes.push_back(class_count(scene, instances));
  }
  std::sort(result.classes.begin(), result.classes.end(),
            [](const ClassCount& x, const ClassCount& y) { return x.label < y.label; });
  return result;
}

SizeResult size(const Scene& scene, const std::string& name_or_id) {
  const ObjectNode& object = scene.single_instance(name_or_id);
  SizeResult result;
  result.object_id = object.id;
  result.label = object.label;
  result.width = object.box.extents.x();
  result.depth = object.box.extents.y();
  result.height = object.box.extents.z();
  result.longest = object.box.extents.maxCoeff();
  return result;
}

DistanceResult distance(const Scene& scene, const std::string& class_a, const std::string& class_b) {
  const auto instances_a = resolve_instances(scene, class_a);
  const auto instances_b = resolve_instances(scene, class_b);

  // Branch and bound over the instance boxes (closest_pair.h): memory and
  // work follow the geometry, not the n x m pairs of two big classes.
  std::vector<const geometry::OrientedBox*> boxes_a, boxes_b;
  for (const ObjectNode* a : instances_a) boxes_a.push_back(&a->box);
  for (const ObjectNode* b : instances_b) boxes_b.push_back(&b->box);
  const auto closest = detail::closest_pair(boxes_a, boxes_b);
  if (!closest) {
    throw Error(ErrorKind::BadArgument,
                "'" + class_a + "' and '" + class_b + "' are the same single object '" +
                    instances_a.front()->id + "'; a distance needs two objects",
                {{"class_a", class_a}, {"class_b", class_b}, {"object_id", instances_a.front()->id}});
  }
  DistanceResult best;
  best.class_a = class_a;
  best.class_b = class_b;
  best.distance = closest->distance.distance;
  best.object_a = instances_a[closest->a]->id;
  best.object_b = instances_b[closest->b]->id;
  best.point_a = closest->distance.point_a;
  best.point_b = closest->distance.point_b;
  return best;
}

ProximityResult proximity(const Scene& scene, const std::string& anchor,
                          const std::vector<std::string>& candidates) {
  if (candidates.empty()) {
    throw Error(ErrorKind::BadArgument, "proximity needs at least one candidate",
                {{"field", "candidates"}});
  }
  ProximityResult result;
  result.anchor = anchor;
  // Candidates naming the same instances (repeats, plurals, other spellings)
  // share one search: a long list costs at most one search per class.
  std::map<std::vector<const ObjectNode*>, DistanceResult> searched;
  for (const std::string& candidate : candidates) {
    const std::vector<const ObjectNode*> instances = resolve_instances(scene, candidate);
    auto known = searched.find(instances);
    if (known == searched.end()) known = searched.emplace(instances, distance(scene, anchor, candidate)).first;
    result.ranking.push_back({candidate, known->second});
  }
  // Stable: equal distances keep the order the candidates were given in.
  std::stable_sort(result.ranking.begin(), result.ranking.end(),
                   [](const ProximityEntry& x, const ProximityEntry& y) {
                     return x.closest.distance < y.closest.distance;
                   });
  result.nearest = result.ranking.front().candidate;
  result.farthest = result.ranking.back().candidate;
  return result;
}

namespace {

RoomMeasure measure(const scene::RoomNode& room) {
  RoomMeasure m;
  m.room_id = room.id;
  m.label = room.label;
  m.width = room.box.extents.x();
  m.depth = room.box.extents.y();
  m.height = room.box.extents.z();
  // The most specific floor description the scene carries.
  if (room.polygon.size() >= 3) {
    m.floor_area = geometry::polygon_area(room.polygon);
    m.area_source = "polygon";
  } else if (room.floor_area) {
    m.floor_area = *room.floor_area;
    m.area_source = "given";
  } else {
    m.floor_area = m.width * m.depth;
    m.area_source = "box";
  }
  return m;
}

}  // namespace

RoomResult room(const Scene& scene, const std::optional<std::string>& room_id) {
  auto room_ids = [&scene] {
    std::vector<std::string> ids;
    for (const auto& r : scene.rooms()) ids.push_back(r.id);
    return ids;
  };
  RoomResult result;
  if (room_id) {
    const scene::RoomNode* found = scene.find_room(*room_id);
    if (!found) {
      throw Error(ErrorKind::NotFound,
                  "room '" + *room_id + "' is not in scene '" + scene.id() +
                      "'; its rooms are listed in details",
                  {{"room_id", *room_id}, {"rooms", room_ids()}});
    }
    result.rooms.push_back(measure(*found));
  } else {
    if (scene.rooms().empty()) {
      throw Error(ErrorKind::NotFound, "scene '" + scene.id() + "' has no rooms", {{"rooms", room_ids()}});
    }
    for (const auto& r : scene.rooms()) result.rooms.push_back(measure(r));
  }
  for (const RoomMeasure& m : result.rooms) result.total_floor_area += m.floor_area;
  return result;
}

namespace {

// The refusals a model's arguments get at the edge (wire::read_tool_call),
// held to the rules router's own calls too, so both read alike.
[[noreturn]] void refuse(const char* tool, const std::string& pointer, const std::string& problem) {
  throw Error(ErrorKind::BadArgument, std::string("tool '") + tool + "': " + pointer + ": " + problem,
              {{"tool", tool}, {"field", pointer}});
}

void require_name(const char* tool, const char* field, const std::string& value) {
  if (value.empty()) refuse(tool, std::string("/") + field, "must be a non-empty string");
}

void require_name(const char* tool, const char* field, const std::optional<std::string>& value) {
  if (value) require_name(tool, field, *value);
}

struct Runner {
  const Scene& scene;

  ToolResult operator()(const CountCall& call) const {
    require_name("count", "class", call.class_name);
    return count(scene, call.class_name);
  }
  ToolResult operator()(const SizeCall& call) const {
    require_name("size", "class", call.class_name);
    require_name("size", "object_id", call.object_id);
    if (call.class_name.has_value() == call.object_id.has_value()) {
      throw Error(ErrorKind::BadArgument, "tool 'size': give exactly one of the arguments 'class' and 'object_id'",
                  {{"tool", "size"}, {"field", "/class"}});
    }
    // An object id must name an object, not fall back to a class of that name.
    return call.object_id ? size(scene, scene.get_object(*call.object_id).id) : size(scene, *call.class_name);
  }
  ToolResult operator()(const DistanceCall& call) const {
    require_name("distance", "class_a", call.class_a);
    require_name("distance", "class_b", call.class_b);
    return distance(scene, call.class_a, call.class_b);
  }
  ToolResult operator()(const ProximityCall& call) const {
    require_name("proximity", "anchor", call.anchor);
    if (call.candidates.empty()) refuse("proximity", "/candidates", "must be a non-empty array of strings");
    for (size_t i = 0; i < call.candidates.size(); ++i) {
      if (call.candidates[i].empty()) {
        refuse("proximity", "/candidates/" + std::to_string(i), "must be a non-empty string");
      }
    }
    return proximity(scene, call.anchor, call.candidates);
  }
  ToolResult operator()(const RoomCall& call) const {
    require_name("room", "room_id", call.room_id);
    return room(scene, call.room_id);
  }
};

struct Name {
  const char* operator()(const CountCall&) const { return "count"; }
  const char* operator()(const SizeCall&) const { return "size"; }
  const char* operator()(const DistanceCall&) const { return "distance"; }
  const char* operator()(const ProximityCall&) const { return "proximity"; }
  const char* operator()(const RoomCall&) const { return "room"; }
};

}  // namespace

const char* tool_name(const ToolCall& call) { return std::visit(Name{}, call); }

ToolResult run(const Scene& scene, const ToolCall& call) { return std::visit(Runner{scene}, call); }

}  // namespace graft::tools
