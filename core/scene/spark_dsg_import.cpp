#include "scene/spark_dsg_import.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>

#include "scene/import_support.h"

namespace graft::scene {
namespace {

using detail::Bounds;
using json_input::Reader;

// Spark-DSG's layer numbers (DsgLayers) in files that predate "layer_names".
constexpr long long kObjectLayer = 2;
constexpr long long kRoomLayer = 4;
constexpr long long kBuildingLayer = 5;

// A flat box (a wall-mounted sign) keeps a volume for the box geometry.
constexpr double kMinExtent = 1e-3;

// Agent poses are of the robot body, not of a camera, and carry no intrinsics.
// Conventions (decided here, once):
//  - the body frame is ROS's (x forward, y left, z up), as Hydra's robots use;
//    the camera looks along body x with OpenCV axes: cam x = -body y,
//    cam y = -body z, cam z = body x;
//  - a nominal 640 x 480 pinhole with a 90 degree horizontal field of view
//    (fx = fy = 320) stands in for the unknown camera.
const Mat3& body_from_cam() {
  static const Mat3 r = (Mat3() << 0, 0, 1,  //
                         -1, 0, 0,           //
                         0, -1, 0)
                            .finished();
  return r;
}
constexpr int kNominalWidth = 640, kNominalHeight = 480;
constexpr double kNominalFocal = 320.0;

// Spark-DSG node ids are NodeSymbols: a category character in the top byte,
// an index in the rest ("O" 12 -> "O12").
std::string symbol_name(uint64_t id) {
  const char category = static_cast<char>(id >> 56);
  const uint64_t index = id & ((uint64_t{1} << 56) - 1);
  const bool printable = category > ' ' && category < 127;
  return printable ? category + std::to_string(index) : std::to_string(id);
}

uint64_t node_id(const Reader& reader) {
  return static_cast<uint64_t>(reader.integer(0));
}

Eigen::Quaterniond read_wxyz_object(const Reader& reader) {
  reader.expect_object();
  Eigen::Quaterniond q(reader.field("w").number(), reader.field("x").number(),
                       reader.field("y").number(), reader.field("z").number());
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-3) reader.fail("quaternion is not unit (norm " + std::to_string(norm) + ")");
  return q.normalized();
}

Vec3 read_vec3(const Reader& reader) {
  if (reader.size() != 3) reader.fail("must be 3 numbers, got " + std::to_string(reader.size()));
  return Vec3(reader.at(0).number(), reader.at(1).number(), reader.at(2).number());
}

// Spark-DSG's BoundingBox: "type", centre and rotation, and either the legacy
// "min"/"max" (files before 1.0.3) or "dimensions".
OrientedBox read_bounding_box(const Reader& reader) {
  reader.expect_object();
  const std::string type = reader.field("type").string();
  if (type != "AABB" && type != "RAABB" && type != "OBB") {
    reader.field("type").fail("object box type '" + type + "' is not AABB, RAABB or OBB");
  }
  OrientedBox box;
  if (reader.has("dimensions")) {
    box.extents = read_vec3(reader.field("dimensions"));
  } else {
    box.extents = read_vec3(reader.field("max")) - read_vec3(reader.field("min"));
  }
  for (int k = 0; k < 3; ++k) {
    if (!(box.extents[k] >= 0)) reader.fail("box dimensions must not be negative");
  }
  box.extents = box.extents.cwiseMax(kMinExtent);
  box.center = reader.has("world_P_center")
                   ? read_vec3(reader.field("world_P_center"))
                   : Vec3(0.5 * (read_vec3(reader.field("max")) + read_vec3(reader.field("min"))));
  // An AABB is axis-aligned whatever rotation it was written with.
  if (type != "AABB" && reader.has("world_R_center")) {
    box.world_from_box = read_wxyz_object(reader.field("world_R_center"));
  }
  return box;
}

// One label space: {"5": "chair"} or, as nlohmann writes a std::map with
// integer keys, [[5, "chair"], ...].
std::map<long long, std::string> read_label_names(const Reader& reader) {
  std::map<long long, std::string> names;
  if (reader.value().is_array()) {
    for (const Reader& pair : reader.items()) {
      if (pair.size() != 2) pair.fail("a label-space entry is [label, name]");
      names[pair.at(0).integer(0)] = pair.at(1).nonempty_string();
    }
    return names;
  }
  for (const auto& [key, name] : reader.members()) {
    long long label = 0;
    std::istringstream in(key);
    if (!(in >> label) || !in.eof() || label < 0) name.fail("label-space key is not a label number");
    names[label] = name.nonempty_string();
  }
  return names;
}

struct LabelSpaces {
  std::map<long long, std::string> objects, rooms;
};

LabelSpaces read_label_spaces(const Reader& labelspaces) {
  LabelSpaces spaces;
  labelspaces.expect_object();
  for (const auto& [key, space] : labelspaces.members()) {
    if (key == "_l" + std::to_string(kObjectLayer) + "p0") spaces.objects = read_label_names(space);
    if (key == "_l" + std::to_string(kRoomLayer) + "p0") spaces.rooms = read_label_names(space);
  }
  return spaces;
}

// The graph's own label spaces, else the sidecar file's; a bad sidecar is an
// error of the graph's load (with the sidecar's name in the message).
LabelSpaces label_spaces(const Reader& root, const std::filesystem::path& file) {
  if (root.has("metadata") && root.field("metadata").has("labelspaces")) {
    return read_label_spaces(root.field("metadata").field("labelspaces"));
  }
  const auto sidecar = spark_dsg_label_space_file(file);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(sidecar, ec)) return {};
  std::ifstream in(sidecar, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const nlohmann::json document = json_input::parse(text.str());
    return read_label_spaces(Reader(document).field("labelspaces"));
  } catch (const json_input::InputError& e) {
    root.fail("label-space file " + sidecar.filename().string() + " at " + e.where() + ": " +
              e.problem());
  }
}

std::string label_name(const std::map<long long, std::string>& names, long long label) {
  auto it = names.find(label);
  return it != names.end() ? it->second : "label_" + std::to_string(label);
}

enum class Kind { Object, Room, Building, Place, Agent, Other };

Kind kind_of(const std::string& type, long long layer) {
  if (type == "AgentNodeAttributes") return Kind::Agent;
  if (type.find("Place") != std::string::npos) return Kind::Place;
  if (type == "RoomNodeAttributes") return Kind::Room;
  if (type.find("Object") != std::string::npos) return Kind::Object;
  if (type == "SemanticNodeAttributes" && layer == kBuildingLayer) return Kind::Building;
  return Kind::Other;
}

struct AgentPose {
  uint64_t id;
  double timestamp;
  Vec3 position;
  Eigen::Quaterniond world_from_body;
};

long room_of_nearest_place(const Vec3& p, const std::vector<Vec3>& places,
                           const std::vector<long>& place_room) {
  long room = -1;
  double best = 0;
  for (size_t i = 0; i < places.size(); ++i) {
    const double d = (places[i] - p).squaredNorm();
    if (place_room[i] >= 0 && (room < 0 || d < best)) {
      room = place_room[i];
      best = d;
    }
  }
  return room;
}

}  // namespace

std::filesystem::path spark_dsg_label_space_file(const std::filesystem::path& graph_file) {
  return graph_file.parent_path() / (graph_file.stem().string() + ".labelspace.json");
}

bool looks_like_spark_dsg(const nlohmann::json& document) {
  return document.is_object() && document.contains("nodes") && document.contains("edges") &&
         (document.contains("layer_ids") || document.contains("layer_keys"));
}

Scene parse_spark_dsg(const nlohmann::json& document, const std::filesystem::path& file) {
  const Reader root(document);
  SceneBuilder scene = detail::imported_scene(file.stem().string(), "spark_dsg.json", "hydra", file);
  const LabelSpaces labels = label_spaces(root, file);

  std::unordered_map<uint64_t, std::pair<Kind, size_t>> nodes;  // id -> kind, position
  std::vector<Vec3> place_positions;
  std::vector<Vec3> room_positions;
  std::vector<AgentPose> agents;
  const Reader node_list = root.field("nodes");
  for (size_t i = 0; i < node_list.size(); ++i) {
    const Reader node = node_list.at(i);
    node.expect_object();
    const uint64_t id = node_id(node.field("id"));
    const long long layer = node.field("layer").integer();
    const Reader attributes = node.field("attributes");
    attributes.expect_object();
    const Kind kind = kind_of(attributes.field("type").string(), layer);
    size_t position = 0;
    switch (kind) {
      case Kind::Object: {
        ObjectNode object;
        object.id = symbol_name(id);
        object.label = label_name(labels.objects, attributes.field("semantic_label").integer(0));
        object.box = read_bounding_box(attributes.field("bounding_box"));
        nlohmann::json extras = {{"semantic_label", attributes.field("semantic_label").value()}};
        if (attributes.has("name")) extras["name"] = attributes.field("name").string();
        object.attributes = extras.dump();
        position = scene.objects().size();
        scene.objects().push_back(std::move(object));
        break;
      }
      case Kind::Room: {
        RoomNode room;
        room.id = symbol_name(id);
        room.label = labels.rooms.empty() ? "room"
                                          : label_name(labels.rooms,
                                                       attributes.field("semantic_label").integer(0));
        position = scene.rooms().size();
        scene.rooms().push_back(room);
        room_positions.push_back(read_vec3(attributes.field("position")));
        break;
      }
      case Kind::Building:
        if (scene.building()) node.fail("a second building (one building per scene)");
        scene.building() = BuildingNode{symbol_name(id), "building", {}};
        break;
      case Kind::Place:
        position = place_positions.size();
        place_positions.push_back(read_vec3(attributes.field("position")));
        break;
      case Kind::Agent: {
        // Files before 1.1.0 keep the timestamp on the node, newer ones in attributes.
        const Reader stamp = attributes.has("timestamp") ? attributes.field("timestamp")
                                                         : node.field("timestamp");
        agents.push_back(AgentPose{id, static_cast<double>(stamp.integer(0)) * 1e-9,
                                   read_vec3(attributes.field("position")),
                                   read_wxyz_object(attributes.field("world_R_body"))});
        break;
      }
      case Kind::Other:
        break;
    }
    if (kind != Kind::Other && !nodes.emplace(id, std::make_pair(kind, position)).second) {
      node.field("id").fail("duplicate node id " + std::to_string(id));
    }
  }
  if (scene.objects().empty()) node_list.fail("graph has no object nodes");

  // Containment from the edges (undirected): room-place, place-object,
  // room-object; building-room needs nothing (one building holds every room).
  std::vector<long> place_room(place_positions.size(), -1);
  std::vector<long> object_room(scene.objects().size(), -1);
  std::vector<long> object_place(scene.objects().size(), -1);
  const Reader edges = root.field("edges");
  for (size_t i = 0; i < edges.size(); ++i) {
    const Reader edge = edges.at(i);
    edge.expect_object();
    auto a = nodes.find(node_id(edge.field("source")));
    auto b = nodes.find(node_id(edge.field("target")));
    if (a == nodes.end() || b == nodes.end()) continue;  // an edge of a layer we skip
    if (a->second.first > b->second.first) std::swap(a, b);  // enum order: Object < Room < Place
    const auto [kind_a, at_a] = a->second;
    const auto [kind_b, at_b] = b->second;
    if (kind_a == Kind::Object && kind_b == Kind::Room) object_room[at_a] = static_cast<long>(at_b);
    if (kind_a == Kind::Object && kind_b == Kind::Place) object_place[at_a] = static_cast<long>(at_b);
    if (kind_a == Kind::Room && kind_b == Kind::Place) place_room[at_b] = static_cast<long>(at_a);
  }

  std::vector<Bounds> room_bounds(scene.rooms().size());
  for (size_t p = 0; p < place_positions.size(); ++p) {
    if (place_room[p] >= 0) room_bounds[place_room[p]].add(place_positions[p]);
  }
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    long room = object_room[i];
    if (room < 0 && object_place[i] >= 0) room = place_room[object_place[i]];
    // Hydra leaves places near walls and doors out of every room: such an
    // object goes to the room of the nearest place that has one.
    if (room < 0) room = room_of_nearest_place(scene.objects()[i].box.center, place_positions, place_room);
    object_room[i] = room;
    if (room >= 0) {
      scene.objects()[i].room_id = scene.rooms()[room].id;
      room_bounds[room].add(scene.objects()[i].box);
    }
  }
  Bounds building_bounds;
  for (size_t r = 0; r < scene.rooms().size(); ++r) {
    if (room_bounds[r].empty()) room_bounds[r].add(room_positions[r]);
    scene.rooms()[r].box = room_bounds[r].box(1.0);
    building_bounds.add(scene.rooms()[r].box);
  }
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    ObjectNode& object = scene.objects()[i];
    const Vec3 room_center = object_room[i] >= 0 ? scene.rooms()[object_room[i]].box.center : object.box.center;
    object.normal = detail::estimated_normal(object.box, room_center);
    object.normal_given = false;  // Spark-DSG objects carry no normal
    building_bounds.add(object.box);
  }
  if (scene.building()) scene.building()->box = building_bounds.box();

  std::stable_sort(agents.begin(), agents.end(),
                   [](const AgentPose& a, const AgentPose& b) { return a.timestamp < b.timestamp; });
  for (const AgentPose& agent : agents) {
    Frame frame;
    frame.index = static_cast<int>(scene.frames().size());
    frame.timestamp = agent.timestamp;
    frame.camera.world_from_cam_rotation = agent.world_from_body.toRotationMatrix() * body_from_cam();
    frame.camera.center = agent.position;
    frame.camera.fx = frame.camera.fy = kNominalFocal;
    frame.camera.cx = kNominalWidth / 2.0;
    frame.camera.cy = kNominalHeight / 2.0;
    frame.camera.width = kNominalWidth;
    frame.camera.height = kNominalHeight;
    scene.frames().push_back(frame);
  }
  return std::move(scene).build();
}

}  // namespace graft::scene
