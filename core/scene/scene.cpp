#include <algorithm>

#include "scene/import_support.h"
#include "scene/scene.h"

namespace graft::scene {

void Scene::index(std::shared_ptr<const ClassVocabulary> vocab) {
  vocabulary = vocab ? std::move(vocab) : std::make_shared<const ClassVocabulary>();
  class_index.clear();
  for (size_t i = 0; i < objects.size(); ++i) {
    objects[i].class_key = ClassVocabulary::fold_spelling(objects[i].label);
    class_index[objects[i].class_key].push_back(i);
  }
  std::map<std::string, int> folded_counts;
  for (const auto& [label, count] : declared_counts) {
    folded_counts[ClassVocabulary::fold_spelling(label)] += count;
  }
  declared_counts = std::move(folded_counts);
  index_ids();
}

namespace {

template <typename Node>
std::unordered_map<std::string, size_t> positions_of(const std::vector<Node>& nodes) {
  std::unordered_map<std::string, size_t> positions;
  for (size_t i = 0; i < nodes.size(); ++i) positions.emplace(nodes[i].id, i);  // the first of a repeated id
  return positions;
}

template <typename Node>
const Node* find_in(const std::vector<Node>& nodes, const std::unordered_map<std::string, size_t>& positions,
                    const std::string& id) {
  const auto it = positions.find(id);
  return it == positions.end() ? nullptr : &nodes[it->second];
}

template <typename Node>
const Node& or_not_found(const Node* node, const char* layer, const std::string& id, const std::string& scene_id) {
  if (node) return *node;
  throw Error(ErrorKind::NotFound, std::string(layer) + " '" + id + "' is not in scene '" + scene_id + "'");
}

}  // namespace

void Scene::index_ids() {
  floor_positions = positions_of(floors.get());
  room_positions = positions_of(rooms.get());
  object_positions = positions_of(objects.get());
}

size_t Scene::position_of(const ObjectNode& object) const {
  const ObjectNode* first = objects.data();
  if (&object >= first && &object < first + objects.size()) return static_cast<size_t>(&object - first);
  return position_of(get_object(object.id));  // one of another version of this scene, found by id
}

const VisibleFrames& Scene::visible_frames_of(const ObjectNode& object) const {
  static const VisibleFrames none;
  const size_t position = position_of(object);
  return position < visible_frames.size() ? visible_frames[position] : none;
}

bool Scene::has_building(const std::string& building_id) const { return find_building(building_id) != nullptr; }
const BuildingNode* Scene::find_building(const std::string& building_id) const {
  return building && building->id == building_id ? &*building : nullptr;  // one building at most
}
const BuildingNode& Scene::get_building(const std::string& building_id) const {
  return or_not_found(find_building(building_id), "building", building_id, id);
}

bool Scene::has_floor(const std::string& floor_id) const { return floor_positions.count(floor_id) > 0; }
const FloorNode* Scene::find_floor(const std::string& floor_id) const {
  return find_in(floors.get(), floor_positions, floor_id);
}
const FloorNode& Scene::get_floor(const std::string& floor_id) const {
  return or_not_found(find_floor(floor_id), "floor", floor_id, id);
}

bool Scene::has_room(const std::string& room_id) const { return room_positions.count(room_id) > 0; }
const RoomNode* Scene::find_room(const std::string& room_id) const { return find_in(rooms.get(), room_positions, room_id); }
const RoomNode& Scene::get_room(const std::string& room_id) const {
  return or_not_found(find_room(room_id), "room", room_id, id);
}

bool Scene::has_object(const std::string& object_id) const { return object_positions.count(object_id) > 0; }
const ObjectNode* Scene::find_object(const std::string& object_id) const {
  return find_in(objects.get(), object_positions, object_id);
}
const ObjectNode& Scene::get_object(const std::string& object_id) const {
  return or_not_found(find_object(object_id), "object", object_id, id);
}

const Frame* Scene::find_frame(int frame_index) const {
  auto it = std::lower_bound(frames.begin(), frames.end(), frame_index,
                             [](const Frame& f, int i) { return f.index < i; });
  return it != frames.end() && it->index == frame_index ? &*it : nullptr;
}

std::optional<std::filesystem::path> Scene::resolve_inside(const std::string& relative_path) const {
  return detail::resolve_inside(base_dir.empty() ? "." : base_dir, relative_path);
}

nlohmann::json Perception::to_json() const {
  nlohmann::json out = {{"setting", setting}};
  if (!detector.empty()) out["detector"] = detector;
  if (!parameters.empty()) out["parameters"] = parameters;
  return out;
}

std::vector<std::string> Scene::resolve_class_keys(const std::string& name) const {
  const std::string spelled = ClassVocabulary::fold_spelling(name);
  if (class_index.count(spelled)) return {spelled};
  std::vector<std::string> keys;
  if (!vocabulary || spelled.empty()) return keys;
  const std::string canonical = vocabulary->fold(spelled);
  for (const auto& entry : class_index) {
    if (vocabulary->fold(entry.first) == canonical) keys.push_back(entry.first);
  }
  return keys;
}

bool Scene::has_class(const std::string& name) const { return !resolve_class_keys(name).empty(); }

std::vector<const ObjectNode*> Scene::instances_of(const std::string& name) const {
  const std::vector<std::string> keys = resolve_class_keys(name);
  if (keys.empty()) {
    nlohmann::json classes = nlohmann::json::array();
    for (const auto& [label, count] : class_counts()) classes.push_back(label);
    throw Error(ErrorKind::NotFound,
                "class '" + name + "' is not in scene '" + id + "'; its classes are listed in details",
                {{"class", name}, {"classes", classes}});
  }
  std::vector<const ObjectNode*> instances;
  for (const auto& key : keys) {
    for (size_t i : class_index.at(key)) instances.push_back(&objects[i]);
  }
  return instances;
}

const ObjectNode& Scene::single_instance(const std::string& name_or_id) const {
  if (const ObjectNode* object = find_object(name_or_id)) return *object;
  const auto instances = instances_of(name_or_id);
  if (instances.size() > 1) {
    nlohmann::json ids = nlohmann::json::array();
    for (const auto* object : instances) ids.push_back(object->id);
    throw Error(ErrorKind::BadArgument,
                "class '" + name_or_id + "' has " + std::to_string(instances.size()) +
                    " instances in scene '" + id + "'; name one by object_id",
                {{"class", name_or_id}, {"instance_ids", ids}});
  }
  return *instances.front();
}

std::vector<std::pair<std::string, int>> Scene::class_counts() const {
  std::vector<std::pair<std::string, int>> counts;
  for (const auto& [key, positions] : class_index) {
    counts.emplace_back(objects[positions.front()].label, count_of(key));
  }
  std::sort(counts.begin(), counts.end());
  return counts;
}

int Scene::count_of(const std::string& class_key) const {
  auto declared = declared_counts.find(class_key);
  if (declared != declared_counts.end()) return declared->second;
  auto it = class_index.find(class_key);
  return it == class_index.end() ? 0 : static_cast<int>(it->second.size());
}

std::string Scene::instance_label(const ObjectNode& object) const {
  auto it = class_index.find(object.class_key);
  if (it == class_index.end() || it->second.size() <= 1) return object.label;
  for (size_t k = 0; k < it->second.size(); ++k) {
    if (&objects[it->second[k]] == &object) return object.label + "#" + std::to_string(k + 1);
  }
  return object.label;
}

namespace detail {

void check_frame_follows(const Frame& previous, const Frame& frame, const std::string& frame_pointer) {
  // Chronological order is what the de-duplication window and appearance
  // order count in, so frames must arrive in it.
  if (frame.index <= previous.index) {
    throw json_input::InputError(json_input::pointer_append(frame_pointer, "index"),
                                 "frame indices must increase (got " + std::to_string(frame.index) + " after " +
                                     std::to_string(previous.index) + ")");
  }
  if (frame.timestamp < previous.timestamp) {
    throw json_input::InputError(json_input::pointer_append(frame_pointer, "timestamp"),
                                 "frames must be in chronological order");
  }
}

}  // namespace detail

Scene with_frames_appended(const Scene& base, std::vector<Frame> frames, const std::string& pointer) {
  if (frames.empty()) throw json_input::InputError(pointer, "give at least one frame to append");
  const Frame* previous = base.frames.empty() ? nullptr : &base.frames.back();
  for (size_t i = 0; i < frames.size(); ++i) {
    if (previous) detail::check_frame_follows(*previous, frames[i], json_input::pointer_append(pointer, std::to_string(i)));
    previous = &frames[i];
  }
  Scene next = base;
  next.version = {};
  next.frames.append(std::move(frames));
  return next;
}

std::string LoadFailure::message() const {
  std::string where = file;
  if (line > 0) where += " line " + std::to_string(line);
  if (!json_path.empty()) where += " at " + json_path;
  return where + ": " + problem;
}

nlohmann::json LoadFailure::to_json() const {
  nlohmann::json out = {{"file", file}, {"json_path", json_path}, {"problem", problem}};
  if (line > 0) out["line"] = line;
  return out;
}

}  // namespace graft::scene
