// A manifest's "detections" entry read into a scene: the detector's files,
// the label map, the score threshold, NMS, and the room from the reconstruction.
#include <algorithm>
#include <charconv>
#include <functional>
#include <unordered_map>

#include "scene/detections.h"
#include "scene/import_support.h"
#include "scene/confined_path.h"
#include "scene/ply_reader.h"

namespace graft::scene {
namespace {

namespace fs = std::filesystem;
using json_input::Reader;

// A file the entry names, confined to the manifest's folder.
fs::path confined_file(const fs::path& base, const Reader& path) {
  const std::string relative = path.nonempty_string();
  // Refused as every manifest path is (confined_path.h), then resolved.
  std::optional<std::string> problem = lexical_confinement_problem(relative);
  if (!problem) problem = confinement_problem(base, relative);
  if (problem) path.fail("the path " + *problem);
  auto resolved = detail::resolve_inside(base, relative);
  if (!resolved) path.fail("'" + relative + "' is not a file inside the manifest's folder");
  return *resolved;
}

LabelSpace label_space_of(const Reader& entry) {
  if (entry.has("labels") == entry.has("label_space")) {
    entry.fail("give exactly one of \"label_space\" (a named one) or \"labels\" ({\"<id>\": name})");
  }
  if (entry.has("labels")) {
    LabelSpace space;
    for (const auto& [id, name] : entry.field("labels").members()) {
      long long value = 0;
      const auto [end, ec] = std::from_chars(id.data(), id.data() + id.size(), value);
      if (ec != std::errc() || end != id.data() + id.size() || value < 0) name.fail("label id '" + id + "' is not a non-negative integer");
      space[value] = name.nonempty_string();
    }
    return space;
  }
  const Reader named = entry.field("label_space");
  auto space = named_label_space(named.string());
  if (!space) {
    std::string known;
    for (const auto& n : label_space_names()) known += (known.empty() ? "" : ", ") + n;
    named.fail("unknown label space '" + named.string() + "' (known: " + known + ")");
  }
  return *space;
}

DetectionSettings settings_of(const Reader& entry) {
  DetectionSettings s;
  if (entry.has("score_threshold")) s.score_threshold = entry.field("score_threshold").number_in(0, 1);
  if (entry.has("nms_iou")) s.nms_iou = entry.field("nms_iou").number_in(0, 1);
  if (entry.has("trim_gap")) s.trim_gap = entry.field("trim_gap").number_in(0.001, 10);
  if (entry.has("room_cell_size")) s.room_cell_size = entry.field("room_cell_size").number_in(0.01, 10);
  return s;
}

// What happened to the detections read, for the provenance.
struct Tally {
  size_t read = 0, below_threshold = 0, structure = 0, empty = 0, duplicates = 0;
};

// The label a detection's id maps to; refuses ids outside the space.
const std::string& label_of(const LabelSpace& space, long long id, const std::function<void(const std::string&)>& fail) {
  auto it = space.find(id);
  if (it == space.end()) fail("label id " + std::to_string(id) + " is not in the label space");
  return it->second;
}

std::vector<Detection> mask3d_detections(const fs::path& list_file, const fs::path& base,
                                         const std::vector<Vec3>& vertices, const LabelSpace& space,
                                         const DetectionSettings& settings, size_t max_lines, Tally& tally) {
  const std::vector<MaskPrediction> predictions =
      read_mask_list(detail::read_text_file(list_file), list_file, max_lines);
  const fs::path list_folder = list_file.parent_path().lexically_relative(fs::canonical(base));
  std::vector<Detection> out;
  for (const MaskPrediction& p : predictions) {
    const detail::TextRecord where(list_file, p.line, "");
    const std::string& label = label_of(space, p.label_id, [&](const std::string& why) { where.fail(why); });
    ++tally.read;
    if (p.confidence < settings.score_threshold) { ++tally.below_threshold; continue; }
    if (is_structure_label(label)) { ++tally.structure; continue; }
    const std::string mask_relative = (list_folder / p.mask_file).string();
    std::optional<std::string> problem = lexical_confinement_problem(mask_relative);
    if (!problem) problem = confinement_problem(base, mask_relative);
    if (problem) where.fail("mask '" + p.mask_file + "': the path " + *problem);
    const auto mask_file = detail::resolve_inside(base, mask_relative);
    if (!mask_file) where.fail("mask '" + p.mask_file + "' is not a file inside the manifest's folder");
    std::vector<Vec3> points;
    for (size_t v : read_mask(detail::read_text_file(*mask_file), *mask_file, vertices.size())) {
      points.push_back(vertices[v]);
    }
    if (points.empty()) { ++tally.empty; continue; }
    out.push_back(Detection{label, p.confidence, fit_gravity_aligned_box(without_stray_points(points, settings.trim_gap))});
  }
  return out;
}

std::vector<Detection> mmdet3d_detections(const fs::path& file, const LabelSpace& space,
                                          const DetectionSettings& settings, const json_input::Limits& limits,
                                          Tally& tally) {
  std::vector<Detection> out;
  try {
    const nlohmann::json document = json_input::parse(detail::read_text_file(file), limits);
    const std::vector<BoxPrediction> boxes = read_mmdet3d_boxes(document);
    for (size_t i = 0; i < boxes.size(); ++i) {
      const std::string& label = label_of(space, boxes[i].label_id, [&](const std::string& why) {
        throw json_input::InputError("/labels_3d/" + std::to_string(i), why);
      });
      ++tally.read;
      if (boxes[i].score < settings.score_threshold) { ++tally.below_threshold; continue; }
      if (is_structure_label(label)) { ++tally.structure; continue; }
      out.push_back(Detection{label, boxes[i].score, boxes[i].box});
    }
  } catch (const json_input::InputError& e) {
    throw SceneFormatError(LoadFailure{file.string(), e.where(), e.problem()});
  }
  return out;
}

}  // namespace

Scene read_detected_scene(const Reader& entry, const std::string& scene_id, const fs::path& manifest,
                          size_t max_lines) {
  entry.allow_only({"kind", "predictions", "mesh", "label_space", "labels", "dataset", "score_threshold",
                    "nms_iou", "trim_gap", "room_cell_size"});
  const fs::path base = manifest.parent_path().empty() ? fs::path(".") : manifest.parent_path();
  const std::string kind = entry.field("kind").string();
  if (kind != "mask3d" && kind != "mmdet3d") entry.field("kind").fail("unknown kind '" + kind + "' (mask3d or mmdet3d)");
  const LabelSpace space = label_space_of(entry);
  const DetectionSettings settings = settings_of(entry);
  const fs::path predictions = confined_file(base, entry.field("predictions"));
  if (kind == "mask3d" && !entry.has("mesh")) entry.fail("a mask3d entry needs the \"mesh\" its masks index");
  std::vector<Vec3> vertices;
  if (entry.has("mesh")) {
    const fs::path mesh = confined_file(base, entry.field("mesh"));
    vertices = read_ply_vertices(detail::read_text_file(mesh), mesh, max_lines);
    if (vertices.empty()) throw SceneFormatError(LoadFailure{mesh.string(), "", "the mesh has no vertices"});
  }

  Tally tally;
  json_input::Limits limits;
  limits.max_array_items = max_lines;
  std::vector<Detection> detections =
      kind == "mask3d" ? mask3d_detections(predictions, base, vertices, space, settings, max_lines, tally)
                       : mmdet3d_detections(predictions, space, settings, limits, tally);
  const size_t before_nms = detections.size();
  detections = suppress_duplicates(detections, settings.nms_iou);
  tally.duplicates = before_nms - detections.size();

  SceneBuilder scene = detail::imported_scene(scene_id, "detections." + kind, entry.has("dataset") ? entry.field("dataset").string() : "", manifest);
  RoomNode room;
  if (!vertices.empty()) {
    room = room_from_footprint(vertices, settings.room_cell_size);
  } else {
    // No reconstruction: the room is the objects' bounds, with no floor area (as VSI-Bench gives no walls).
    detail::Bounds bounds;
    for (const Detection& d : detections) bounds.add(d.box);
    room.id = "room_0";
    room.box = bounds.empty() ? OrientedBox{} : bounds.box();
  }
  std::unordered_map<std::string, int> numbered;
  for (const Detection& d : detections) {
    ObjectNode object;
    object.label = d.label;
    object.id = ClassVocabulary::fold_spelling(d.label);
    std::replace(object.id.begin(), object.id.end(), ' ', '_');
    object.id += "_" + std::to_string(++numbered[object.id]);
    object.room_id = room.id;
    object.box = d.box;
    object.normal = detail::estimated_normal(d.box, room.box.center);
    object.normal_given = false;
    object.attributes = nlohmann::json{{"score", d.score}}.dump();
    scene.objects().push_back(std::move(object));
  }
  scene.rooms().push_back(room);
  scene.perception().setting = "detected";
  scene.perception().detector = kind;
  nlohmann::json parameters = {
      {"label_space", entry.has("label_space") ? entry.field("label_space").string() : "custom"},
      {"score_threshold", settings.score_threshold},
      {"nms_iou", settings.nms_iou},
      {"room_cell_size", settings.room_cell_size},
      {"detections", tally.read},
      {"below_threshold", tally.below_threshold},
      {"structure", tally.structure},
      {"duplicates", tally.duplicates},
      {"objects", scene.objects().size()}};
  if (kind == "mask3d") {
    parameters["trim_gap"] = settings.trim_gap;
    parameters["empty_masks"] = tally.empty;
  }
  scene.perception().parameters = parameters.dump();
  return std::move(scene).build();
}

}  // namespace graft::scene
