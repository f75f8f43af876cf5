// Scene graphs from a detector's output ("realistic perception"): the same
// graph the ground-truth importers build (one room holding the objects, as
// the VSI-Bench import), from what Mask3D or an mmdetection3d model such as
// UniDet3D writes, with its provenance in Scene::perception.
//
// Formats, read as the tools write them:
// - "mask3d": the ScanNet benchmark's instance submission, as Mask3D's
//   trainer/trainer.py InstanceSegmentation.export writes it (JonasSchult/Mask3D
//   at 0e5c32e): <scene>.txt lines `pred_mask/<scene>_<n>.txt <label_id>
//   <confidence>`, mask paths relative to that file, each mask one 0/1 per
//   line per vertex of the reconstruction (np.savetxt "%d"), label ids the
//   benchmark's (ScanNet/ScanNet BenchmarkScripts/ScanNet200/
//   scannet200_constants.py at 520d564), with the reconstruction's PLY.
// - "mmdet3d": the per-scene JSON of mmdetection3d's inferencer
//   (mmdet3d/apis/inferencers/base_3d_inferencer.py pred2dict at 0b42058):
//   {"labels_3d": [...], "scores_3d": [...], "bboxes_3d": [[x, y, z, dx, dy,
//   dz, yaw], ...], "box_type_3d": "Depth"|"LiDAR"}. In both box modes
//   (mmdet3d/structures/bbox_3d/depth_box3d.py at 6649f41) (x, y, z) is the
//   box's bottom centre, the sizes lie along the box's own x, y, z before the
//   yaw, and the yaw turns about +z from +x towards +y. Camera boxes (y down)
//   are refused. labels_3d index the model's class list: UniDet3D's are in
//   filaPro/unidet3d configs/unidet3d_1xb8_scannet_s3dis_multiscan_3rscan_
//   scannetpp_arkitscenes.py at 5c0a209. UniDet3D's own tools/test.py saves
//   no predictions (its metric keeps them in memory), so its boxes reach a
//   file through mmdetection3d's inferencer.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/json_input.h"
#include "scene/scene.h"

namespace graft::scene {

// What turns detections into objects; each a setting of the manifest entry.
struct DetectionSettings {
  double score_threshold = 0.5;  // detections scoring below are dropped
  // Class-wise NMS: a box whose oriented 3D IoU with a higher-scoring box of
  // the same class exceeds this is a duplicate (Mask3D's and UniDet3D's own
  // test-time NMS use 0.5-0.55 on their raw queries; 0.25 also merges the
  // looser duplicates that survive them).
  double nms_iou = 0.25;
  // Outlier trim of mask vertices: they are binned into cubes of this edge
  // (m); the 26-connected group of occupied cubes holding most vertices is
  // the object, vertices outside it are stray.
  double trim_gap = 0.10;
  double room_cell_size = 0.10;  // m, the occupancy-grid cell of the room's floor area
};

// Class names by label id.
using LabelSpace = std::map<long long, std::string>;
// "scannet20" and "scannet200" (benchmark label ids, as Mask3D writes them),
// "unidet3d_scannet", "unidet3d_arkitscenes", "unidet3d_scannetpp" (0-based
// class indices, as mmdet3d writes labels_3d). Nothing for other names.
std::optional<LabelSpace> named_label_space(const std::string& name);
std::vector<std::string> label_space_names();
// Labels that name the reconstruction's structure, not an object (wall, floor,
// ceiling): their detections are dropped.
bool is_structure_label(const std::string& label);

// One detection, after the label map.
struct Detection {
  std::string label;
  double score = 0.0;
  OrientedBox box;
};

// --- Geometry -------------------------------------------------------------
// The points of the largest group (trim rule in DetectionSettings::trim_gap).
std::vector<Vec3> without_stray_points(const std::vector<Vec3>& points, double gap);
// The gravity-aligned box of least footprint holding every point: z from the
// points' height range, yaw from the minimum-area rectangle of their 2D convex
// hull (rotating calipers: one side of that rectangle lies on a hull edge),
// reported in [0, pi/2) with extents along the box's own x and y.
// Requires at least one point.
OrientedBox fit_gravity_aligned_box(const std::vector<Vec3>& points);
// Intersection over union of two solid boxes' volumes, exact for boxes with
// a vertical axis (footprint polygons clipped, times the height overlap).
double oriented_iou(const OrientedBox& a, const OrientedBox& b);
// Class-wise non-maximum suppression at `iou` (DetectionSettings::nms_iou):
// survivors in their input order.
std::vector<Detection> suppress_duplicates(const std::vector<Detection>& detections, double iou);
// The room of a reconstruction: its box fitted to every point, its floor area
// the occupied cells of the points' footprint on a grid of `cell_size`.
RoomNode room_from_footprint(const std::vector<Vec3>& points, double cell_size);

// --- Readers (bytes in their documented layouts) ----------------------------
struct MaskPrediction {
  std::string mask_file;  // as written, relative to the list's folder
  long long label_id = 0;
  double confidence = 0.0;
  size_t line = 0;
};
// A Mask3D / ScanNet benchmark <scene>.txt. Throws SceneFormatError naming the line.
std::vector<MaskPrediction> read_mask_list(std::string_view text, const std::filesystem::path& file,
                                           size_t max_lines);
// The vertex indices a mask file selects: exactly `vertex_count` lines of 0
// or 1. Throws SceneFormatError naming the line.
std::vector<size_t> read_mask(std::string_view text, const std::filesystem::path& file, size_t vertex_count);

struct BoxPrediction {
  long long label_id = 0;
  double score = 0.0;
  OrientedBox box;  // gravity centre, yaw about +z
};
// An mmdet3d prediction JSON. Throws json_input::InputError naming the pointer.
std::vector<BoxPrediction> read_mmdet3d_boxes(const nlohmann::json& document);

// --- The manifest's "detections" entries -------------------------------------
// The scene `scene_id` from one entry (`entry`, of the manifest `manifest`):
// {"kind": "mask3d"|"mmdet3d", "predictions": path, "mesh": path (required for
// mask3d), "label_space": name | "labels": {"<id>": name}, "dataset",
// "score_threshold", "nms_iou", "trim_gap", "room_cell_size"}. Paths are
// relative to the manifest's folder and must resolve inside it. Text files are
// read within `max_lines` lines (and the PLY within as many vertices).
// Throws json_input::InputError for the entry's own fields, SceneFormatError
// for the files it names.
Scene read_detected_scene(const json_input::Reader& entry, const std::string& scene_id,
                          const std::filesystem::path& manifest, size_t max_lines);

}  // namespace graft::scene
