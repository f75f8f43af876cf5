#include "scene/mp3d_house_import.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/json_input.h"  // nlohmann::json, for the attributes' JSON text
#include "scene/import_support.h"

namespace graft::scene {
namespace {

using detail::TextRecord;

constexpr double kMinExtent = 1e-3;      // a flat object keeps a volume
constexpr double kAxisTolerance = 1e-3;  // written with 6 significant digits

// The region codes of the house_segmentations documentation.
const std::map<std::string, std::string>& region_labels() {
  static const std::map<std::string, std::string> labels = {
      {"a", "bathroom"},      {"b", "bedroom"},     {"c", "closet"},
      {"d", "dining room"},   {"e", "entryway"},    {"f", "family room"},
      {"g", "garage"},        {"h", "hallway"},     {"i", "library"},
      {"j", "laundry room"},  {"k", "kitchen"},     {"l", "living room"},
      {"m", "meeting room"},  {"n", "lounge"},      {"o", "office"},
      {"p", "porch"},         {"r", "rec room"},    {"s", "stairs"},
      {"t", "toilet"},        {"u", "utility room"}, {"v", "tv room"},
      {"w", "gym"},           {"x", "outdoor"},     {"y", "balcony"},
      {"z", "other room"},    {"B", "bar"},         {"C", "classroom"},
      {"D", "dining booth"},  {"S", "spa"},         {"Z", "junk"},
      {"-", "region"}};
  return labels;
}

// xlo ylo zlo xhi yhi zhi from field i.
OrientedBox aabb(const TextRecord& r, size_t i) {
  const Vec3 lo = r.vec3(i), hi = r.vec3(i + 3);
  if (!(hi.array() >= lo.array()).all()) r.fail("box has a high corner below its low corner");
  OrientedBox box;
  box.center = 0.5 * (lo + hi);
  box.extents = (hi - lo).cwiseMax(kMinExtent);
  return box;
}

// Names in the category table write spaces as '#'; '-' is "no name".
std::string category_name(std::string name) {
  std::replace(name.begin(), name.end(), '#', ' ');
  return name == "-" ? "" : name;
}

struct Category {
  std::string raw, mpcat40;
  long mpcat40_id = -1;
};

struct Surface {
  long region = -1;
  bool floor = false;
  std::vector<Vec2> polygon;
};

// Positions of records by their written index (indices must be unique).
class IndexMap {
 public:
  void add(const TextRecord& r, long index, size_t position, const char* what) {
    if (index < 0 || !positions_.emplace(index, position).second) {
      r.fail(std::string("duplicate or negative ") + what + " index " + std::to_string(index));
    }
  }
  long find(long index) const {
    auto it = positions_.find(index);
    return it == positions_.end() ? -1 : static_cast<long>(it->second);
  }

 private:
  std::map<long, size_t> positions_;
};

// The I line's camera in our convention. Matterport's GAPS tools read the 16
// extrinsic numbers (row-major) as world-to-camera, for a camera looking along
// -z with y up (OpenGL axes), and the intrinsics for images whose origin is
// the bottom-left corner. OpenCV axes flip y and z, and a top-left origin
// moves the principal point to height - cy.
geometry::PinholeCamera image_camera(const TextRecord& r) {
  Eigen::Matrix4d cam_from_world;
  for (int k = 0; k < 16; ++k) cam_from_world(k / 4, k % 4) = r.number(6 + k);
  const Mat3 cam_gl_from_world = cam_from_world.topLeftCorner<3, 3>();
  if (!geometry::is_rotation(cam_gl_from_world, kAxisTolerance)) r.fail("extrinsic rotation is not a rotation");
  geometry::PinholeCamera camera;
  const Mat3 cv_from_gl = Eigen::Vector3d(1, -1, -1).asDiagonal();
  camera.world_from_cam_rotation = cam_gl_from_world.transpose() * cv_from_gl;
  camera.center = -cam_gl_from_world.transpose() * cam_from_world.topRightCorner<3, 1>();
  camera.fx = r.number(22);
  camera.cx = r.number(24);
  camera.fy = r.number(26);
  camera.width = static_cast<int>(r.index(31));
  camera.height = static_cast<int>(r.index(32));
  camera.cy = camera.height - r.number(27);
  if (!(camera.fx > 0 && camera.fy > 0) || camera.width <= 0 || camera.height <= 0) {
    r.fail("image has no usable intrinsics or size");
  }
  return camera;
}

}  // namespace

std::string mp3d_region_label(const std::string& code) {
  auto it = region_labels().find(code);
  return it == region_labels().end() ? "region" : it->second;
}

bool looks_like_mp3d_house(std::string_view text) { return text.substr(0, 6) == "ASCII "; }

Scene parse_mp3d_house(std::string_view text, const std::filesystem::path& file,
                       size_t max_lines) {
  SceneBuilder scene = detail::imported_scene(file.stem().string(), "mp3d.house", "matterport3d", file);

  IndexMap levels, regions, surfaces, categories, objects, images;
  std::vector<Surface> surface_list;
  std::vector<Category> category_list;
  struct PendingObject {
    size_t line;
    long region, category;
  };
  std::vector<PendingObject> pending;
  std::vector<std::pair<long, Frame>> frames;

  size_t last_line = 0;
  detail::for_each_record(text, file, max_lines, [&](const TextRecord& r) {
    last_line = r.line();
    if (r.empty()) return;
    const std::string_view kind = r.kind();
    if (r.line() == 1) {
      r.require(2);
      if (kind != "ASCII" || r.text(1) != "1.1") r.fail("not an ASCII 1.1 house file");
    } else if (kind == "H") {
      r.require(24);
      if (r.text(1) != "-") scene.id() = r.text(1);
      scene.building() = BuildingNode{"house", "house", aabb(r, 18)};
    } else if (kind == "L") {
      r.require(13);
      FloorNode floor;
      floor.id = "level_" + std::to_string(r.index(1));
      floor.label = "level";
      floor.building_id = "house";
      floor.box = aabb(r, 7);
      levels.add(r, r.index(1), scene.floors().size(), "level");
      scene.floors().push_back(floor);
    } else if (kind == "R") {
      r.require(15);
      RoomNode room;
      room.id = "region_" + std::to_string(r.index(1));
      room.label = mp3d_region_label(r.text(5));
      const long level = levels.find(r.index(2));
      if (r.index(2) >= 0 && level < 0) r.fail("unknown level " + r.text(2) + " (levels come first)");
      if (level >= 0) room.floor_id = scene.floors()[level].id;
      room.box = aabb(r, 9);
      regions.add(r, r.index(1), scene.rooms().size(), "region");
      scene.rooms().push_back(room);
    } else if (kind == "S") {
      r.require(17);
      Surface surface;
      surface.region = regions.find(r.index(2));
      if (r.index(2) >= 0 && surface.region < 0) r.fail("unknown region " + r.text(2));
      surface.floor = r.text(4) == "F";
      surfaces.add(r, r.index(1), surface_list.size(), "surface");
      surface_list.push_back(surface);
    } else if (kind == "V") {
      r.require(10);
      const long surface = surfaces.find(r.index(2));
      if (surface < 0) r.fail("unknown surface " + r.text(2));
      const Vec3 p = r.vec3(4);
      surface_list[surface].polygon.emplace_back(p.x(), p.y());
    } else if (kind == "C") {
      r.require(6);
      Category category{category_name(r.text(3)), category_name(r.text(5)), r.index(4)};
      categories.add(r, r.index(1), category_list.size(), "category");
      category_list.push_back(category);
    } else if (kind == "O") {
      r.require(16);
      ObjectNode object;
      object.id = "object_" + std::to_string(r.index(1));
      objects.add(r, r.index(1), scene.objects().size(), "object");  // ids must be unique
      object.box.center = r.vec3(4);
      const Vec3 a0 = r.vec3(7).normalized(), a1 = r.vec3(10).normalized();
      Mat3 axes;
      axes << a0, a1, a0.cross(a1);
      if (!geometry::is_rotation(axes, kAxisTolerance)) r.fail("object axes are not orthonormal");
      object.box.world_from_box = Eigen::Quaterniond(axes).normalized();
      const Vec3 radii = r.vec3(13);
      if ((radii.array() < 0).any()) r.fail("object radius is negative");
      object.box.extents = (2.0 * radii).cwiseMax(kMinExtent);  // radii are half-extents
      pending.push_back({r.line(), r.index(2), r.index(3)});
      scene.objects().push_back(std::move(object));
    } else if (kind == "I") {
      r.require(36);
      Frame frame;
      frame.camera = image_camera(r);
      images.add(r, r.index(1), frames.size(), "image");
      frames.emplace_back(r.index(1), frame);
    } else if (kind != "P" && kind != "E") {
      r.fail("unknown record '" + std::string(kind) + "'");
    }
  });
  if (scene.objects().empty()) TextRecord(file, last_line, "").fail("house has no objects");

  for (size_t i = 0; i < scene.objects().size(); ++i) {
    ObjectNode& object = scene.objects()[i];
    const TextRecord where(file, pending[i].line, "");
    const long room = regions.find(pending[i].region);
    if (pending[i].region >= 0 && room < 0) where.fail("unknown region " + std::to_string(pending[i].region));
    if (room >= 0) object.room_id = scene.rooms()[room].id;
    const long category = categories.find(pending[i].category);
    if (pending[i].category >= 0 && category < 0) {
      where.fail("unknown category " + std::to_string(pending[i].category));
    }
    const Category named = category >= 0 ? category_list[category] : Category{};
    object.label = !named.raw.empty() ? named.raw : !named.mpcat40.empty() ? named.mpcat40 : "unlabeled";
    object.attributes = nlohmann::json{{"raw_category", named.raw}, {"mpcat40", named.mpcat40},
                                       {"mpcat40_id", named.mpcat40_id}}.dump();
    object.normal = detail::estimated_normal(object.box, room >= 0 ? scene.rooms()[room].box.center
                                                                   : object.box.center);
    object.normal_given = false;  // a house file gives boxes, not facings
  }
  // A room's floor is its floor surfaces' polygons; the largest is its outline.
  for (const Surface& surface : surface_list) {
    if (!surface.floor || surface.region < 0 || surface.polygon.size() < 3) continue;
    RoomNode& room = scene.rooms()[surface.region];
    const double area = geometry::polygon_area(surface.polygon);
    if (area <= 0) continue;
    if (room.polygon.empty() || area > geometry::polygon_area(room.polygon)) room.polygon = surface.polygon;
    room.floor_area = room.floor_area.value_or(0.0) + area;
  }
  std::sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [index, frame] : frames) {
    // No capture times are written: images are numbered in capture order.
    frame.index = static_cast<int>(index);
    frame.timestamp = static_cast<double>(index);
    scene.frames().push_back(frame);
  }
  return std::move(scene).build();
}

}  // namespace graft::scene
