// Importer for VSI-Bench scene metadata (one file, many scenes). Each scene
// becomes one room holding its objects; room_size is the room's floor area and
// object_counts the declared counts (a few scenes list duplicate boxes).
#include <algorithm>
#include <array>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "scene/import_support.h"
#include "scene/json_geometry.h"
#include "scene/scene.h"

namespace graft::scene {
namespace detail {
namespace {

using json_input::Reader;

// N numbers of the array `reader` points at. The common case is read straight
// from the value; anything else goes through the reader, whose refusal names
// the JSON pointer and the problem (building pointers for every number of
// 20,000 boxes would cost more than the rest of the import).
template <int N>
Eigen::Matrix<double, N, 1> numbers(const Reader& reader) {
  const nlohmann::json& value = reader.value();
  Eigen::Matrix<double, N, 1> v;
  bool plain = value.is_array() && value.size() == N;
  for (int i = 0; i < N && plain; ++i) {
    plain = value[i].is_number();
    if (plain) v[i] = value[i].get<double>();
    plain = plain && std::isfinite(v[i]);
  }
  return plain ? v : read_vector<N>(reader);
}

// "normalizedAxes" (given as its 9 numbers) is row-major with one box axis per
// row, so the rotation whose columns are the axes is its transpose.
Mat3 rotation_of(const Eigen::Matrix<double, 9, 1>& numbers, const Reader& reader) {
  Mat3 rows;
  for (int i = 0; i < 9; ++i) rows(i / 3, i % 3) = numbers[i];
  Mat3 r = rows.transpose();
  // A left-handed axis set describes the same solid box with one axis negated.
  if (r.determinant() < 0) r.col(2) = -r.col(2);
  if (!geometry::is_rotation(r, 1e-4)) reader.fail("box axes are not orthonormal");
  return r;
}

// A box as written: centroid, axesLengths and normalizedAxes, the numbers
// that make two listings of one box "the same box".
using BoxKey = std::array<double, 15>;

struct BoxKeyHash {
  size_t operator()(const BoxKey& key) const {
    size_t h = 0;
    for (double x : key) {
      const double canonical = x == 0 ? 0.0 : x;  // -0 and 0 are one number
      h = h * 1000003u ^ std::hash<double>()(canonical);
    }
    return h;
  }
};

// What the importer has seen of one class (all spellings that fold alike).
struct ClassBoxes {
  size_t numbered = 0;  // boxes listed under the spellings already read
  std::unordered_set<BoxKey, BoxKeyHash> keys;
};

std::string dataset_from_file(const std::filesystem::path& file) {
  const std::string stem = file.stem().string();
  const auto cut = stem.find("_meta_info");
  return cut == std::string::npos ? "vsibench" : stem.substr(0, cut);
}

Scene parse_one(const Reader& node, const std::string& scene_id,
                const std::filesystem::path& file) {
  node.expect_object();
  SceneBuilder scene;
  scene.id() = scene_id;
  scene.source_format() = "vsibench.meta";
  scene.source_file() = file;
  scene.base_dir() = file.parent_path();
  scene.dataset() = node.has("dataset") ? node.field("dataset").string() : dataset_from_file(file);

  RoomNode room;
  room.id = "room_0";
  room.label = "room";
  room.floor_area = node.field("room_size").positive_number();
  const Vec3 room_center =
      node.has("room_center") ? read_vector<3>(node.field("room_center")) : Vec3::Zero();

  const Reader boxes = node.field("object_bbox");
  boxes.expect_object();
  Bounds bounds;
  // Spellings that fold alike ("chair", "Chair", "chairs") are one class: its
  // ids are numbered across all of them, and duplicates are found among all.
  std::unordered_map<std::string, ClassBoxes> classes;
  for (const auto& item : boxes.value().items()) {
    const std::string& label = item.key();
    const Reader list = boxes.field(label);
    const std::string folded = ClassVocabulary::fold_spelling(label);
    ClassBoxes& seen = classes[folded];
    const size_t count = list.size();
    for (size_t i = 0; i < count; ++i) {
      const Reader b = list.at(i);
      b.expect_object();
      ObjectNode object;
      object.label = label;
      object.id = folded;
      std::replace(object.id.begin(), object.id.end(), ' ', '_');
      object.id += "_" + std::to_string(seen.numbered + i + 1);
      object.room_id = room.id;
      object.box.center = numbers<3>(b.field("centroid"));
      const Reader extents = b.field("axesLengths");
      object.box.extents = numbers<3>(extents);
      for (int k = 0; k < 3; ++k) {
        if (!(object.box.extents[k] > 0)) extents.at(k).fail("extent must be positive");
      }
      const Reader axes = b.field("normalizedAxes");
      const Eigen::Matrix<double, 9, 1> axis_numbers = numbers<9>(axes);
      // Some scenes list a class's boxes twice over, verbatim; object_counts
      // counts them once, and so must the objects (else "the printer" is ambiguous).
      BoxKey key;
      for (int k = 0; k < 3; ++k) {
        key[k] = object.box.center[k];
        key[3 + k] = object.box.extents[k];
      }
      for (int k = 0; k < 9; ++k) key[6 + k] = axis_numbers[k];
      if (!seen.keys.insert(key).second) continue;
      object.box.world_from_box = Eigen::Quaterniond(rotation_of(axis_numbers, axes));
      object.normal = estimated_normal(object.box, room_center);
      object.normal_given = false;
      bounds.add(object.box);
      scene.objects().push_back(std::move(object));
    }
    seen.numbered += count;
  }
  if (scene.objects().empty()) boxes.fail("scene has no objects");
  // The room box is the objects' bounding box: VSI-Bench gives no walls.
  room.box = bounds.box();
  scene.rooms().push_back(room);

  if (node.has("object_counts")) {
    for (const auto& [label, count] : node.field("object_counts").members()) {
      scene.declared_counts()[label] =
          static_cast<int>(count.integer(0, std::numeric_limits<int>::max()));
    }
  }
  return std::move(scene).build();
}

}  // namespace

bool looks_like_vsibench(const nlohmann::json& document) {
  if (!document.is_object() || document.empty() || document.contains("format")) return false;
  const auto& first = document.begin().value();
  return first.is_object() && first.contains("object_bbox");
}

ParsedFile parse_vsibench(const nlohmann::json& document, const std::filesystem::path& file) {
  ParsedFile parsed;
  for (const auto& [scene_id, node] : json_input::Reader(document).members()) {
    try {
      parsed.scenes.push_back(parse_one(node, scene_id, file));
    } catch (const json_input::InputError& e) {
      parsed.failures.push_back(LoadFailure{file.string(), e.where(), e.problem()});
    }
  }
  return parsed;
}

}  // namespace detail
}  // namespace graft::scene
