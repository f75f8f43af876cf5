// The native "graft.scene/1" JSON format (schema: openapi/scene.schema.json).
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "scene/import_support.h"
#include "scene/json_geometry.h"
#include "scene/scene.h"
#include "scene/scene_documents.h"

namespace graft::scene {
namespace detail {

using json_input::Reader;

// float32 round-trips and hand-typed values drift by far less than this.
constexpr double kUnitTolerance = 1e-3;
// Frame indices, counts and pixel sizes are ints; larger literals are refused, not narrowed.
constexpr long long kMaxInt = std::numeric_limits<int>::max();

Eigen::Quaterniond read_unit_quaternion(const Reader& reader) {
  const Eigen::Vector4d wxyz = read_vector<4>(reader);
  const double norm = wxyz.norm();
  if (norm < 1e-9) reader.fail("quaternion is zero");
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    reader.fail("quaternion is not unit (norm " + std::to_string(norm) + ")");
  }
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized();
}

Vec3 read_unit_vector(const Reader& reader) {
  const Vec3 v = read_vector<3>(reader);
  const double norm = v.norm();
  if (norm < 1e-9) reader.fail("vector is zero");
  if (std::abs(norm - 1.0) > kUnitTolerance) {
    reader.fail("vector is not unit (norm " + std::to_string(norm) + ")");
  }
  return v / norm;
}

namespace {

OrientedBox read_box(const Reader& reader, bool rotation_required) {
  reader.expect_object();
  OrientedBox box;
  box.center = read_vector<3>(reader.field("center"));
  const Reader extents = reader.field("extents");
  box.extents = read_vector<3>(extents);
  for (int i = 0; i < 3; ++i) {
    if (!(box.extents[i] > 0)) extents.at(i).fail("extent must be positive");
  }
  if (rotation_required || reader.has("rotation")) {
    box.world_from_box = read_unit_quaternion(reader.field("rotation"));
  }
  return box;
}

// What every layer's node has: a unique id (unique within the scene, across
// layers), a class (required for objects; the layer's name when absent above
// them), a reference to its parent in the layer above, and a box.
struct Layer {
  const char* name;        // building | floor | room | object
  const char* parent_key;  // the field naming the parent ("building", ...); null for the building
  bool class_required;
  bool rotation_required;
};
constexpr Layer kBuildingLayer{"building", nullptr, false, false};
constexpr Layer kFloorLayer{"floor", "building", false, false};
constexpr Layer kRoomLayer{"room", "floor", false, false};
constexpr Layer kObjectLayer{"object", "room", true, true};

struct NodeHead {
  std::string id, label, parent;
  OrientedBox box;
};

// The layer of every id read so far, to refuse repeats and check parents.
using LayerOfId = std::map<std::string, std::string>;

// The one node-reading step of every layer; a parent must be a node of the
// layer above read before it.
NodeHead read_node(const Reader& node, const Layer& layer, LayerOfId& layer_of) {
  node.expect_object();
  NodeHead head;
  const Reader id = node.field("id");
  head.id = id.nonempty_string();
  if (!layer_of.emplace(head.id, layer.name).second) id.fail("duplicate id '" + head.id + "'");
  head.label = layer.class_required || node.has("class") ? node.field("class").nonempty_string() : layer.name;
  if (layer.parent_key && node.has(layer.parent_key)) {
    const Reader parent = node.field(layer.parent_key);
    head.parent = parent.string();
    const auto known = layer_of.find(head.parent);
    if (known == layer_of.end() || known->second != layer.parent_key) {
      parent.fail("unknown " + std::string(layer.parent_key) + " '" + head.parent + "'");
    }
  }
  head.box = read_box(node.field("box"), layer.rotation_required);
  return head;
}

std::vector<Vec2> read_polygon(const Reader& reader) {
  const size_t n = reader.size();
  if (n < 3) reader.fail("a polygon needs at least 3 points");
  std::vector<Vec2> points;
  for (size_t i = 0; i < n; ++i) points.push_back(read_vector<2>(reader.at(i)));
  if (geometry::polygon_area(points) <= 0) reader.fail("polygon has zero area");
  return points;
}

Frame read_frame(const Reader& reader) {
  reader.expect_object();
  Frame frame;
  frame.index = static_cast<int>(reader.field("index").integer(0, kMaxInt));
  frame.timestamp = reader.field("timestamp").number();
  const Reader pose = reader.field("world_from_cam");
  const Reader rotation = pose.field("rotation");
  if (rotation.size() != 3) rotation.fail("expected 3 rows of 3 numbers");
  Mat3 r;
  for (int row = 0; row < 3; ++row) r.row(row) = read_vector<3>(rotation.at(row)).transpose();
  if (!geometry::is_rotation(r, 1e-4)) rotation.fail("rotation is not orthonormal with det +1");
  frame.camera.world_from_cam_rotation = r;
  frame.camera.center = read_vector<3>(pose.field("translation"));
  const Reader intrinsics = reader.field("intrinsics");
  frame.camera.fx = intrinsics.field("fx").positive_number();
  frame.camera.fy = intrinsics.field("fy").positive_number();
  frame.camera.cx = intrinsics.field("cx").number();
  frame.camera.cy = intrinsics.field("cy").number();
  frame.camera.width = static_cast<int>(intrinsics.field("width").integer(1, kMaxInt));
  frame.camera.height = static_cast<int>(intrinsics.field("height").integer(1, kMaxInt));
  if (reader.has("image")) frame.image_path = reader.field("image").nonempty_string();
  return frame;
}

}  // namespace

Scene parse_native(const nlohmann::json& document, const std::filesystem::path& file) {
  const Reader root(document);
  const std::string format = root.field("format").string();
  if (format != "graft.scene/1") {
    root.field("format").fail("unsupported format '" + format + "' (expected graft.scene/1)");
  }
  SceneBuilder scene;
  scene.source_format() = format;
  scene.source_file() = file;
  scene.base_dir() = file.parent_path();
  scene.id() = root.field("scene_id").nonempty_string();
  if (root.has("dataset")) scene.dataset() = root.field("dataset").string();
  if (root.has("perception")) {
    const Reader perception = root.field("perception");
    perception.allow_only({"setting", "detector", "parameters"});
    scene.perception().setting = perception.field("setting").string();
    if (scene.perception().setting != "ground_truth" && scene.perception().setting != "detected") {
      perception.field("setting").fail("must be \"ground_truth\" or \"detected\"");
    }
    if (perception.has("detector")) scene.perception().detector = perception.field("detector").string();
    if (perception.has("parameters")) {
      perception.field("parameters").expect_object();
      const nlohmann::json& parameters = perception.field("parameters").value();
      if (!parameters.empty()) scene.perception().parameters = parameters.dump();
    }
  }

  LayerOfId layer_of;
  if (root.has("building")) {
    const NodeHead head = read_node(root.field("building"), kBuildingLayer, layer_of);
    scene.building() = BuildingNode{head.id, head.label, head.box};
  }
  if (root.has("floors")) {
    for (const Reader& node : root.field("floors").items()) {
      const NodeHead head = read_node(node, kFloorLayer, layer_of);
      scene.floors().push_back(FloorNode{head.id, head.label, head.parent, head.box});
    }
  }
  if (root.has("rooms")) {
    for (const Reader& node : root.field("rooms").items()) {
      const NodeHead head = read_node(node, kRoomLayer, layer_of);
      RoomNode room{head.id, head.label, head.parent, head.box, {}, std::nullopt};
      if (node.has("polygon")) room.polygon = read_polygon(node.field("polygon"));
      if (node.has("floor_area")) room.floor_area = node.field("floor_area").positive_number();
      scene.rooms().push_back(std::move(room));
    }
  }
  const Reader objects = root.field("objects");
  std::vector<VisibleFrames> visible_frames;
  for (const Reader& node : objects.items()) {
    const NodeHead head = read_node(node, kObjectLayer, layer_of);
    ObjectNode object;
    object.id = head.id;
    object.label = head.label;
    object.room_id = head.parent;
    object.box = head.box;
    object.normal = read_unit_vector(node.field("normal"));
    object.normal_given = !(node.has("normal_estimated") && node.field("normal_estimated").boolean());
    VisibleFrames& visible = visible_frames.emplace_back();
    if (node.has("visible_frames")) {
      for (const Reader& frame : node.field("visible_frames").items()) {
        visible.push_back(static_cast<int>(frame.integer(0, kMaxInt)));
      }
      object.visible_frames_given = true;
    }
    if (node.has("attributes")) {
      node.field("attributes").expect_object();
      const nlohmann::json& attributes = node.field("attributes").value();
      if (!attributes.empty()) object.attributes = attributes.dump();
    }
    scene.objects().push_back(std::move(object));
  }
  if (root.has("frames")) scene.frames() = parse_frames(root.field("frames"));
  for (size_t i = 0; i < visible_frames.size(); ++i) {
    for (size_t k = 0; k < visible_frames[i].size(); ++k) {
      const int index = visible_frames[i][k];
      if (!scene.find_frame(index)) {
        objects.at(i).field("visible_frames").at(k).fail("unknown frame index " + std::to_string(index));
      }
    }
  }
  scene.visible_frames() = std::move(visible_frames);
  if (root.has("object_counts")) {
    const Reader counts = root.field("object_counts");
    for (const auto& [label, count] : counts.members()) {
      scene.declared_counts()[label] = static_cast<int>(count.integer(0, kMaxInt));
    }
  }
  return std::move(scene).build();
}

}  // namespace detail

std::vector<Frame> parse_frames(const json_input::Reader& frames) {
  std::vector<Frame> parsed;
  const size_t n = frames.size();
  parsed.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const json_input::Reader frame = frames.at(i);
    parsed.push_back(detail::read_frame(frame));
    if (i > 0) detail::check_frame_follows(parsed[i - 1], parsed[i], frame.pointer());
  }
  return parsed;
}

namespace {

nlohmann::json box_json(const OrientedBox& box) {
  const auto& q = box.world_from_box;
  return {{"center", {box.center.x(), box.center.y(), box.center.z()}},
          {"extents", {box.extents.x(), box.extents.y(), box.extents.z()}},
          {"rotation", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json to_native_json(const Perception& perception) {
  nlohmann::json out = {{"setting", perception.setting}};
  if (!perception.detector.empty()) out["detector"] = perception.detector;
  if (!perception.parameters.empty()) out["parameters"] = nlohmann::json::parse(perception.parameters);
  return out;
}

nlohmann::json to_native_json(const Scene& scene) {
  nlohmann::json out = {{"format", "graft.scene/1"}, {"scene_id", scene.id()}};
  if (!scene.dataset().empty()) out["dataset"] = scene.dataset();
  if (scene.perception().setting != "ground_truth") out["perception"] = to_native_json(scene.perception());
  if (scene.building()) {
    out["building"] = {{"id", scene.building()->id},
                       {"class", scene.building()->label},
                       {"box", box_json(scene.building()->box)}};
  }
  out["floors"] = nlohmann::json::array();
  for (const auto& floor : scene.floors()) {
    nlohmann::json node = {{"id", floor.id}, {"class", floor.label}, {"box", box_json(floor.box)}};
    if (!floor.building_id.empty()) node["building"] = floor.building_id;
    out["floors"].push_back(node);
  }
  out["rooms"] = nlohmann::json::array();
  for (const auto& room : scene.rooms()) {
    nlohmann::json node = {{"id", room.id}, {"class", room.label}, {"box", box_json(room.box)}};
    if (!room.floor_id.empty()) node["floor"] = room.floor_id;
    if (!room.polygon.empty()) {
      node["polygon"] = nlohmann::json::array();
      for (const auto& p : room.polygon) node["polygon"].push_back({p.x(), p.y()});
    }
    if (room.floor_area) node["floor_area"] = *room.floor_area;
    out["rooms"].push_back(node);
  }
  out["objects"] = nlohmann::json::array();
  for (const auto& object : scene.objects()) {
    nlohmann::json node = {{"id", object.id},
                           {"class", object.label},
                           {"box", box_json(object.box)},
                           {"normal", vec_json(object.normal)}};
    if (!object.room_id.empty()) node["room"] = object.room_id;
    if (!object.normal_given) node["normal_estimated"] = true;
    if (object.visible_frames_given) node["visible_frames"] = scene.visible_frames_of(object).to_vector();
    if (!object.attributes.empty()) node["attributes"] = nlohmann::json::parse(object.attributes);
    out["objects"].push_back(node);
  }
  if (!scene.frames().empty()) {
    out["frames"] = nlohmann::json::array();
    for (const auto& frame : scene.frames()) {
      const auto& cam = frame.camera;
      nlohmann::json rotation = nlohmann::json::array();
      for (int row = 0; row < 3; ++row) {
        rotation.push_back({cam.world_from_cam_rotation(row, 0), cam.world_from_cam_rotation(row, 1),
                            cam.world_from_cam_rotation(row, 2)});
      }
      nlohmann::json node = {
          {"index", frame.index},
          {"timestamp", frame.timestamp},
          {"world_from_cam", {{"rotation", rotation}, {"translation", vec_json(cam.center)}}},
          {"intrinsics",
           {{"fx", cam.fx}, {"fy", cam.fy}, {"cx", cam.cx}, {"cy", cam.cy},
            {"width", cam.width}, {"height", cam.height}}}};
      if (!frame.image_path.empty()) node["image"] = frame.image_path;
      out["frames"].push_back(node);
    }
  }
  if (!scene.declared_counts().empty()) out["object_counts"] = scene.declared_counts().get();
  return out;
}

std::string native_graph_text(const Scene& scene) {
  nlohmann::json graph = to_native_json(scene);
  graph.erase("frames");
  return graph.dump();
}

}  // namespace graft::scene
