// The generated scene written again in the formats of the field, so tests can
// load each export and check it answers as the native scene does. Each writer
// follows its format's documentation, the reverse of the importer's reading.
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.h"
#include "scenegen.h"

namespace graft::scenegen {

namespace fs = std::filesystem;
using geometry::Mat3;
using scene::Scene;

namespace {

void write_file(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw Error(ErrorKind::Internal, "could not write " + file.string());
}

// Full precision, so an export's numbers are the scene's numbers.
std::string num(double x) {
  std::ostringstream out;
  out << std::setprecision(17) << (x == 0 ? 0.0 : x);
  return out.str();
}
std::string nums(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

std::pair<Vec3, Vec3> aabb(const OrientedBox& box) {
  Vec3 lo = box.center, hi = box.center;
  for (const Vec3& c : box.corners()) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  return {lo, hi};
}

std::string no_spaces(std::string name) {  // the category table writes spaces as '#'
  for (char& c : name) if (c == ' ') c = '#';
  return name;
}

// The region code of the documentation for the room labels the generator uses.
std::string region_code(const std::string& label) {
  static const std::map<std::string, std::string> codes = {
      {"living room", "l"}, {"hallway", "h"}, {"bedroom", "b"}, {"bathroom", "a"}, {"kitchen", "k"}};
  auto it = codes.find(label);
  return it == codes.end() ? "z" : it->second;
}

// Matterport3D .house: world-to-camera extrinsics for a camera looking down
// -z with y up (OpenGL axes), intrinsics for a bottom-left image origin.
std::string house_text(const Scene& scene) {
  std::ostringstream h;
  std::map<std::string, size_t> categories;
  for (const auto& object : scene.objects()) categories.emplace(object.label, categories.size());
  size_t vertices = 0;
  for (const auto& room : scene.rooms()) vertices += room.polygon.size();
  const auto [lo, hi] = aabb(scene.building()->box);
  h << "ASCII 1.1\n";
  h << "H " << scene.id() << "_mp3d - " << scene.frames().size() << " 0 " << vertices << " " << scene.rooms().size()
    << " 0 " << scene.objects().size() << " " << categories.size() << " " << scene.rooms().size() << " 0 1  0 0 0 0 0  "
    << nums(lo) << " " << nums(hi) << "  0 0 0 0 0\n";
  h << "L 0 " << scene.rooms().size() << " - " << nums(scene.building()->box.center) << " " << nums(lo) << " "
    << nums(hi) << "  0 0 0 0 0\n";
  std::map<std::string, size_t> region_of;
  for (size_t r = 0; r < scene.rooms().size(); ++r) {
    const auto& room = scene.rooms()[r];
    region_of[room.id] = r;
    const auto [rlo, rhi] = aabb(room.box);
    h << "R " << r << " 0 0 0 " << region_code(room.label) << " " << nums(room.box.center) << " " << nums(rlo)
      << " " << nums(rhi) << " " << num(rhi.z() - rlo.z()) << " 0 0 0 0\n";
  }
  for (size_t r = 0; r < scene.rooms().size(); ++r) {
    const auto [rlo, rhi] = aabb(scene.rooms()[r].box);
    h << "S " << r << " " << r << " 0 F " << nums(scene.rooms()[r].box.center) << " 0 0 1 " << nums(rlo) << " "
      << nums(Vec3(rhi.x(), rhi.y(), rlo.z())) << " 0 0 0 0 0\n";
  }
  size_t v = 0;
  for (size_t r = 0; r < scene.rooms().size(); ++r) {
    const double z = aabb(scene.rooms()[r].box).first.z();
    for (const Vec2& p : scene.rooms()[r].polygon) {
      h << "V " << v++ << " " << r << " F " << nums(Vec3(p.x(), p.y(), z)) << " 0 0 1 0 0 0\n";
    }
  }
  const Mat3 gl_from_cv = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (const auto& frame : scene.frames()) {
    const auto& cam = frame.camera;
    const Mat3 cam_gl_from_world = (cam.world_from_cam_rotation * gl_from_cv).transpose();
    const Vec3 t = -cam_gl_from_world * cam.center;
    h << "I " << frame.index << " -1 frame " << 0 << " " << 0;
    for (int row = 0; row < 3; ++row) {
      h << " " << num(cam_gl_from_world(row, 0)) << " " << num(cam_gl_from_world(row, 1)) << " "
        << num(cam_gl_from_world(row, 2)) << " " << num(t[row]);
    }
    h << " 0 0 0 1  " << num(cam.fx) << " 0 " << num(cam.cx) << " 0 " << num(cam.fy) << " "
      << num(cam.height - cam.cy) << " 0 0 1  " << cam.width << " " << cam.height << " " << nums(cam.center)
      << " 0 0 0 0 0\n";
  }
  for (const auto& [label, index] : categories) {
    h << "C " << index << " " << index << " " << no_spaces(label) << " " << index << " " << no_spaces(label)
      << " 0 0 0 0 0\n";
  }
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const auto& object = scene.objects()[i];
    const Mat3 axes = object.box.axes();
    auto region = region_of.find(object.room_id);
    h << "O " << i << " " << (region == region_of.end() ? -1L : static_cast<long>(region->second)) << " "
      << categories.at(object.label) << " " << nums(object.box.center) << " " << nums(axes.col(0)) << " "
      << nums(axes.col(1)) << " " << nums(object.box.half_extents()) << " 0 0 0 0 0 0 0 0\n";
  }
  return h.str();
}

// Spark-DSG JSON as Spark-DSG 1.1 writes it: node ids are NodeSymbols, object
// labels named through the metadata's label space, rooms bounded by two
// places at their box corners, agents (ROS body frame: x ahead, z up) at the
// frames' poses.
nlohmann::json dsg_json(const Scene& scene) {
  const auto symbol = [](char c, uint64_t i) { return (static_cast<uint64_t>(c) << 56) | i; };
  const auto quat = [](const Eigen::Quaterniond& q) {
    return nlohmann::json{{"w", q.w()}, {"x", q.x()}, {"y", q.y()}, {"z", q.z()}};
  };
  nlohmann::json nodes = nlohmann::json::array(), edges = nlohmann::json::array();
  std::map<std::string, int> labels;
  nlohmann::json object_names = nlohmann::json::array(), room_names = nlohmann::json::array();
  for (const auto& object : scene.objects()) {
    if (labels.emplace(object.label, static_cast<int>(labels.size())).second) {
      object_names.push_back({labels[object.label], object.label});
    }
  }
  std::map<std::string, uint64_t> room_node;
  for (size_t r = 0; r < scene.rooms().size(); ++r) {
    const auto& room = scene.rooms()[r];
    room_node[room.id] = symbol('R', r);
    room_names.push_back({static_cast<int>(r), room.label});
    nodes.push_back({{"id", symbol('R', r)}, {"layer", 4}, {"partition", 0},
                     {"attributes", {{"type", "RoomNodeAttributes"}, {"semantic_label", r},
                                     {"position", {room.box.center.x(), room.box.center.y(), room.box.center.z()}}}}});
    const auto [lo, hi] = aabb(room.box);
    for (int k = 0; k < 2; ++k) {
      const Vec3 p = k == 0 ? lo : hi;
      const uint64_t place = symbol('p', 2 * r + k);
      nodes.push_back({{"id", place}, {"layer", 3}, {"partition", 0},
                       {"attributes", {{"type", "PlaceNodeAttributes"}, {"position", {p.x(), p.y(), p.z()}}}}});
      edges.push_back({{"source", symbol('R', r)}, {"target", place}, {"info", {{"type", "EdgeAttributes"}}}});
    }
    edges.push_back({{"source", symbol('B', 0)}, {"target", symbol('R', r)}, {"info", {{"type", "EdgeAttributes"}}}});
  }
  nodes.push_back({{"id", symbol('B', 0)}, {"layer", 5}, {"partition", 0},
                   {"attributes", {{"type", "SemanticNodeAttributes"}, {"semantic_label", 0}}}});
  for (size_t i = 0; i < scene.objects().size(); ++i) {
    const auto& object = scene.objects()[i];
    const auto& b = object.box;
    nodes.push_back(
        {{"id", symbol('O', i)}, {"layer", 2}, {"partition", 0},
         {"attributes",
          {{"type", "ObjectNodeAttributes"}, {"semantic_label", labels.at(object.label)}, {"name", object.id},
           {"position", {b.center.x(), b.center.y(), b.center.z()}},
           {"bounding_box",
            {{"type", "OBB"}, {"dimensions", {b.extents.x(), b.extents.y(), b.extents.z()}},
             {"world_P_center", {b.center.x(), b.center.y(), b.center.z()}},
             {"world_R_center", quat(b.world_from_box)}}}}}});
    if (room_node.count(object.room_id)) {
      edges.push_back({{"source", room_node.at(object.room_id)}, {"target", symbol('O', i)},
                       {"info", {{"type", "EdgeAttributes"}}}});
    }
  }
  const Mat3 cam_from_body = (Mat3() << 0, -1, 0, 0, 0, -1, 1, 0, 0).finished();
  for (const auto& frame : scene.frames()) {
    const Eigen::Quaterniond world_from_body(frame.camera.world_from_cam_rotation * cam_from_body);
    const Vec3& p = frame.camera.center;
    nodes.push_back({{"id", symbol('a', frame.index)}, {"layer", 2}, {"partition", 97},
                     {"attributes", {{"type", "AgentNodeAttributes"},
                                     {"timestamp", static_cast<int64_t>(std::llround(frame.timestamp * 1e9))},
                                     {"position", {p.x(), p.y(), p.z()}},
                                     {"world_R_body", quat(world_from_body.normalized())}}}});
  }
  return {{"SPARK_DSG_header", {{"project_name", "main"}, {"version", {{"major", 1}, {"minor", 1}, {"patch", 2}}}}},
          {"directed", false}, {"multigraph", false},
          {"layer_keys", {{{"layer", 2}, {"partition", 0}}, {{"layer", 3}, {"partition", 0}},
                          {{"layer", 4}, {"partition", 0}}, {{"layer", 5}, {"partition", 0}}}},
          {"metadata", {{"labelspaces", {{"_l2p0", object_names}, {"_l4p0", room_names}}}}},
          {"nodes", nodes}, {"edges", edges}};
}

// A VSI-Bench meta entry (one room: the format has no others) and a ScanNet
// SensReader export of the frames, whose poses are camera-to-world in a scan
// world that axisAlignment (a yaw and a shift) takes to the scene's.
void write_scannet(const Scene& scene, const fs::path& dir) {
  const std::string id = scene.id() + "_scannet";
  nlohmann::json boxes = nlohmann::json::object();
  for (const auto& object : scene.objects()) {
    const Mat3 axes = object.box.axes();
    nlohmann::json rows = nlohmann::json::array();
    for (int k = 0; k < 3; ++k) for (int c = 0; c < 3; ++c) rows.push_back(axes(c, k));  // one axis per row
    boxes[object.label].push_back({{"centroid", {object.box.center.x(), object.box.center.y(), object.box.center.z()}},
                                   {"axesLengths", {object.box.extents.x(), object.box.extents.y(), object.box.extents.z()}},
                                   {"normalizedAxes", rows}});
  }
  double area = 0;
  for (const auto& room : scene.rooms()) area += geometry::polygon_area(room.polygon);
  const Vec3& c = scene.building()->box.center;
  const nlohmann::json meta = {{id, {{"dataset", "scannet"}, {"room_size", area}, {"room_center", {c.x(), c.y(), c.z()}},
                                     {"object_bbox", boxes}}}};
  write_file(dir / "scannet_meta" / (scene.id() + "_meta_info.json"), meta.dump(1));

  Eigen::Matrix4d alignment = Eigen::Matrix4d::Identity();
  alignment.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.5, Vec3::UnitZ()).toRotationMatrix();
  alignment.topRightCorner<3, 1>() = Vec3(-3.0, 1.5, 0.0);
  const fs::path frames = dir / "scannet" / id;
  const auto matrix_text = [](const Eigen::Matrix4d& m) {
    std::string text;
    for (int r = 0; r < 4; ++r) text += num(m(r, 0)) + " " + num(m(r, 1)) + " " + num(m(r, 2)) + " " + num(m(r, 3)) + "\n";
    return text;
  };
  std::string flat;
  for (int k = 0; k < 16; ++k) flat += " " + num(alignment(k / 4, k % 4));
  const auto& cam0 = scene.frames().front().camera;
  write_file(frames / (id + ".txt"), "colorHeight = " + std::to_string(cam0.height) + "\ncolorWidth = " +
                                         std::to_string(cam0.width) + "\naxisAlignment =" + flat + "\n");
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k(0, 0) = cam0.fx;
  k(1, 1) = cam0.fy;
  k(0, 2) = cam0.cx;
  k(1, 2) = cam0.cy;
  write_file(frames / "intrinsic" / "intrinsic_color.txt", matrix_text(k));
  for (const auto& frame : scene.frames()) {
    Eigen::Matrix4d world_from_cam = Eigen::Matrix4d::Identity();
    world_from_cam.topLeftCorner<3, 3>() = frame.camera.world_from_cam_rotation;
    world_from_cam.topRightCorner<3, 1>() = frame.camera.center;
    write_file(frames / "pose" / (std::to_string(frame.index) + ".txt"), matrix_text(alignment.inverse() * world_from_cam));
  }
  const nlohmann::json manifest = {{"format", "graft.manifest/1"},
                                   {"scenes", {"scannet_meta/" + scene.id() + "_meta_info.json"}},
                                   {"frames", {{id, "scannet/" + id}}}};
  write_file(dir / (scene.id() + "_manifest.json"), manifest.dump(1));
}

}  // namespace

void write_exports(const Scene& scene, const fs::path& dir) {
  if (!scene.building() || scene.frames().empty()) {
    throw Error(ErrorKind::BadArgument, "exports need a scene with a building and frames");
  }
  write_file(dir / (scene.id() + "_mp3d.house"), house_text(scene));
  write_file(dir / (scene.id() + "_dsg.json"), dsg_json(scene).dump());
  write_scannet(scene, dir);
}

}  // namespace graft::scenegen
