#include <algorithm>

#include "scene/import_support.h"
#include "scene/scene.h"

namespace graft::scene {

namespace {

template <typename Node>
std::unordered_map<std::string, size_t> positions_of(const std::vector<Node>& nodes) {
  std::unordered_map<std::string, size_t> positions;
  for (size_t i = 0; i < nodes.size(); ++i) positions.emplace(nodes[i].id, i);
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

// Whether a layer holds what the base's does without having been written:
// the same block, or both empty.
template <typename Layer>
bool as_base(const Layer& layer, const Layer& base) {
  return layer.shares_storage_with(base) || (layer.empty() && base.empty());
}

[[noreturn]] void broken(const Scene& scene, const std::string& invariant) {
  throw Error(ErrorKind::Internal, "scene '" + scene.id() + "' breaks an invariant: " + invariant);
}

}  // namespace

SceneBuilder::SceneBuilder(const Scene& base) : scene_(base), base_(base) { scene_.version_ = {}; }

Scene SceneBuilder::build() const& { return SceneBuilder(*this).build(); }

Scene SceneBuilder::build() && {
  Scene scene = std::move(scene_);
  if (!scene.vocabulary_) scene.vocabulary_ = std::make_shared<const ClassVocabulary>();
  const Scene& read = scene;  // read through const: writing a layer would detach it
  const bool graph_as_base = as_base(read.objects_, base_.objects_) && as_base(read.rooms_, base_.rooms_) &&
                             as_base(read.floors_, base_.floors_) && read.building_.has_value() == base_.building_.has_value() &&
                             (!read.building_ || read.building_->id == base_.building_->id);
  const bool counts_as_base = as_base(read.given_counts_, base_.given_counts_);
  // What the base shares needs neither indexing nor checking again: appending
  // frames keeps every node, index and count where it was.
  if (!graph_as_base) {
    for (size_t i = 0; i < read.objects_.size(); ++i) {
      const std::string key = ClassVocabulary::fold_spelling(read.objects_[i].label);
      if (read.objects_[i].class_key != key) scene.objects_[i].class_key = key;
    }
    std::map<std::string, std::vector<size_t>> class_index;
    for (size_t i = 0; i < read.objects_.size(); ++i) class_index[read.objects_[i].class_key].push_back(i);
    scene.class_index_ = std::move(class_index);
    scene.floor_positions_ = positions_of(read.floors_.get());
    scene.room_positions_ = positions_of(read.rooms_.get());
    scene.object_positions_ = positions_of(read.objects_.get());
    if (read.floor_positions_.size() != read.floors_.size()) broken(read, "a floor id is repeated");
    if (read.room_positions_.size() != read.rooms_.size()) broken(read, "a room id is repeated");
    if (read.object_positions_.size() != read.objects_.size()) broken(read, "an object id is repeated");
    for (const FloorNode& floor : read.floors_) {
      if (!floor.building_id.empty() && !read.find_building(floor.building_id)) {
        broken(read, "floor '" + floor.id + "' names an unknown building");
      }
    }
    for (const RoomNode& room : read.rooms_) {
      if (!room.floor_id.empty() && !read.has_floor(room.floor_id)) broken(read, "room '" + room.id + "' names an unknown floor");
    }
    for (const ObjectNode& object : read.objects_) {
      if (!object.room_id.empty() && !read.has_room(object.room_id)) {
        broken(read, "object '" + object.id + "' names an unknown room");
      }
    }
  }
  if (!counts_as_base || !graph_as_base) {
    std::map<std::string, int> folded_counts;
    for (const auto& [label, count] : read.given_counts_) folded_counts[ClassVocabulary::fold_spelling(label)] += count;
    scene.declared_counts_ = std::move(folded_counts);
  }
  // Frames: chronological, checked from the first one the base does not share.
  size_t first_unchecked = 0;
  while (first_unchecked < read.frames_.chunk_count() && first_unchecked < base_.frames_.chunk_count() &&
         &read.frames_.chunk(first_unchecked) == &base_.frames_.chunk(first_unchecked)) {
    ++first_unchecked;
  }
  size_t position = 0;
  for (size_t c = 0; c < first_unchecked; ++c) position += read.frames_.chunk(c).size();
  for (size_t i = position == 0 ? 1 : position; i < read.frames_.size(); ++i) {
    const Frame& previous = read.frames_[i - 1];
    const Frame& frame = read.frames_[i];
    if (frame.index <= previous.index || frame.timestamp < previous.timestamp) {
      broken(read, "frame " + std::to_string(frame.index) + " does not follow frame " + std::to_string(previous.index));
    }
  }
  if (read.visible_frames_.size() > read.objects_.size()) broken(read, "more visible-frame sets than objects");
  return scene;
}

ScenePtr SceneBuilder::build_shared() const { return std::make_shared<const Scene>(build()); }

Scene with_vocabulary(const Scene& scene, std::shared_ptr<const ClassVocabulary> vocabulary) {
  SceneBuilder next(scene);
  next.vocabulary() = std::move(vocabulary);
  return std::move(next).build();
}

Scene with_visible_frames(const Scene& scene, SharedVector<VisibleFrames> sets) {
  SceneBuilder next(scene);
  next.visible_frames() = std::move(sets);
  return std::move(next).build();
}

size_t Scene::position_of(const ObjectNode& object) const {
  const ObjectNode* first = objects_.data();
  if (&object >= first && &object < first + objects_.size()) return static_cast<size_t>(&object - first);
  return position_of(get_object(object.id));  // one of another version of this scene, found by id
}

const VisibleFrames& Scene::visible_frames_of(const ObjectNode& object) const {
  static const VisibleFrames none;
  const size_t position = position_of(object);
  return position < visible_frames_.size() ? visible_frames_[position] : none;
}

bool Scene::has_building(const std::string& building_id) const { return find_building(building_id) != nullptr; }
const BuildingNode* Scene::find_building(const std::string& building_id) const {
  return building_ && building_->id == building_id ? &*building_ : nullptr;  // one building at most
}
const BuildingNode& Scene::get_building(const std::string& building_id) const {
  return or_not_found(find_building(building_id), "building", building_id, id_);
}

bool Scene::has_floor(const std::string& floor_id) const { return floor_positions_.count(floor_id) > 0; }
const FloorNode* Scene::find_floor(const std::string& floor_id) const {
  return find_in(floors_.get(), floor_positions_, floor_id);
}
const FloorNode& Scene::get_floor(const std::string& floor_id) const {
  return or_not_found(find_floor(floor_id), "floor", floor_id, id_);
}

bool Scene::has_room(const std::string& room_id) const { return room_positions_.count(room_id) > 0; }
const RoomNode* Scene::find_room(const std::string& room_id) const { return find_in(rooms_.get(), room_positions_, room_id); }
const RoomNode& Scene::get_room(const std::string& room_id) const {
  return or_not_found(find_room(room_id), "room", room_id, id_);
}

bool Scene::has_object(const std::string& object_id) const { return object_positions_.count(object_id) > 0; }
const ObjectNode* Scene::find_object(const std::string& object_id) const {
  return find_in(objects_.get(), object_positions_, object_id);
}
const ObjectNode& Scene::get_object(const std::string& object_id) const {
  return or_not_found(find_object(object_id), "object", object_id, id_);
}

const Frame* Scene::find_frame(int frame_index) const {
  auto it = std::lower_bound(frames_.begin(), frames_.end(), frame_index,
                             [](const Frame& f, int i) { return f.index < i; });
  return it != frames_.end() && it->index == frame_index ? &*it : nullptr;
}

std::optional<std::filesystem::path> Scene::resolve_inside(const std::string& relative_path) const {
  return detail::resolve_inside(base_dir_.empty() ? "." : base_dir_, relative_path);
}

std::vector<std::string> Scene::resolve_class_keys(const std::string& name) const {
  const std::string spelled = ClassVocabulary::fold_spelling(name);
  if (class_index_.count(spelled)) return {spelled};
  std::vector<std::string> keys;
  if (!vocabulary_ || spelled.empty()) return keys;
  const std::string canonical = vocabulary_->fold(spelled);
  for (const auto& entry : class_index_) {
    if (vocabulary_->fold(entry.first) == canonical) keys.push_back(entry.first);
  }
  return keys;
}

bool Scene::has_class(const std::string& name) const { return !resolve_class_keys(name).empty(); }

std::vector<const ObjectNode*> Scene::instances_of(const std::string& name) const {
  const std::vector<std::string> keys = resolve_class_keys(name);
  if (keys.empty()) {
    std::vector<std::string> classes;
    for (const auto& [label, count] : class_counts()) classes.push_back(label);
    throw Error(ErrorKind::NotFound,
                "class '" + name + "' is not in scene '" + id_ + "'; its classes are listed in details",
                {{"class", name}, {"classes", classes}});
  }
  std::vector<const ObjectNode*> instances;
  for (const auto& key : keys) {
    for (size_t i : class_index_.at(key)) instances.push_back(&objects_[i]);
  }
  return instances;
}

const ObjectNode& Scene::single_instance(const std::string& name_or_id) const {
  if (const ObjectNode* object = find_object(name_or_id)) return *object;
  const auto instances = instances_of(name_or_id);
  if (instances.size() > 1) {
    std::vector<std::string> ids;
    for (const auto* object : instances) ids.push_back(object->id);
    throw Error(ErrorKind::BadArgument,
                "class '" + name_or_id + "' has " + std::to_string(instances.size()) +
                    " instances in scene '" + id_ + "'; name one by object_id",
                {{"class", name_or_id}, {"instance_ids", ids}});
  }
  return *instances.front();
}

std::vector<std::pair<std::string, int>> Scene::class_counts() const {
  std::vector<std::pair<std::string, int>> counts;
  for (const auto& [key, positions] : class_index_) {
    counts.emplace_back(objects_[positions.front()].label, count_of(key));
  }
  std::sort(counts.begin(), counts.end());
  return counts;
}

int Scene::count_of(const std::string& class_key) const {
  auto declared = declared_counts_.find(class_key);
  if (declared != declared_counts_.end()) return declared->second;
  auto it = class_index_.find(class_key);
  return it == class_index_.end() ? 0 : static_cast<int>(it->second.size());
}

std::string Scene::instance_label(const ObjectNode& object) const {
  auto it = class_index_.find(object.class_key);
  if (it == class_index_.end() || it->second.size() <= 1) return object.label;
  for (size_t k = 0; k < it->second.size(); ++k) {
    if (&objects_[it->second[k]] == &object) return object.label + "#" + std::to_string(k + 1);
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

void SceneBuilder::append_frames(std::vector<Frame> frames, const std::string& pointer) {
  if (frames.empty()) throw json_input::InputError(pointer, "give at least one frame to append");
  const Frame* previous = scene_.frames_.empty() ? nullptr : &scene_.frames_.back();
  for (size_t i = 0; i < frames.size(); ++i) {
    if (previous) detail::check_frame_follows(*previous, frames[i], json_input::pointer_append(pointer, std::to_string(i)));
    previous = &frames[i];
  }
  scene_.frames_.append(std::move(frames));
}

Scene with_frames_appended(const Scene& base, std::vector<Frame> frames, const std::string& pointer) {
  SceneBuilder next(base);
  next.append_frames(std::move(frames), pointer);
  return std::move(next).build();
}

std::string LoadFailure::message() const {
  std::string where = file;
  if (line > 0) where += " line " + std::to_string(line);
  if (!json_path.empty()) where += " at " + json_path;
  return where + ": " + problem;
}

}  // namespace graft::scene
