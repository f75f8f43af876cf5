// Realistic perception: scenes built from detector output (scene/detections.h).
// The fixtures are written by the tests in the tools' documented layouts: a
// reconstruction of two boxes and a chair-shaped cluster as a PLY, Mask3D's
// ScanNet-benchmark masks selecting them, and mmdetection3d's prediction JSON,
// with known answers (extents, yaw, what NMS, the threshold and the label map
// keep).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "scene/detections.h"
#include "scene/ply_reader.h"
#include "scene/scene.h"
#include "scene/scene_documents.h"
#include "wire/wire.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::scene::Detection;
using graft::scene::OrientedBox;
using graft::scene::SceneFormatError;
using graft::scene::SceneStore;
using graft::scene::Vec3;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

// Surface samples of a box every `step` m (faces only, as a mesh's vertices).
std::vector<Vec3> box_surface(const Vec3& center, const Vec3& extents, double yaw, double step = 0.05) {
  std::vector<Vec3> points;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 h = extents / 2;
  Eigen::Vector3i n;
  for (int k = 0; k < 3; ++k) n[k] = std::max(1, static_cast<int>(std::round(extents[k] / step)));
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        if (i != 0 && i != n[0] && j != 0 && j != n[1] && k != 0 && k != n[2]) continue;  // inside
        const Vec3 local(-h.x() + extents.x() * i / n[0], -h.y() + extents.y() * j / n[1], -h.z() + extents.z() * k / n[2]);
        points.push_back(center + r * local);
      }
  return points;
}

void append(std::vector<Vec3>& to, const std::vector<Vec3>& from) { to.insert(to.end(), from.begin(), from.end()); }

// A chair of 0.5 x 0.5 footprint at (cx, cy): four legs to the seat at 0.45 m,
// a 5 cm seat, a back up to 0.9 m. Its box is x, y in c +- 0.25 and z in [0, 0.9].
std::vector<Vec3> chair(double cx, double cy) {
  std::vector<Vec3> points;
  for (double dx : {-0.225, 0.225})
    for (double dy : {-0.225, 0.225}) append(points, box_surface({cx + dx, cy + dy, 0.2}, {0.05, 0.05, 0.4}, 0));
  append(points, box_surface({cx, cy, 0.425}, {0.5, 0.5, 0.05}, 0));
  append(points, box_surface({cx, cy + 0.225, 0.675}, {0.5, 0.05, 0.45}, 0));
  return points;
}

struct Ply {
  std::vector<Vec3> vertices;
  // The mesh as ScanNet writes _vh_clean_2.ply: x y z float, colours uchar,
  // then a face element of uchar-counted int lists (not read).
  std::string ascii() const {
    std::string s = "ply\nformat ascii 1.0\ncomment made by the test\nelement vertex " + std::to_string(vertices.size()) +
                    "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                    "property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    char line[128];
    for (const Vec3& v : vertices) {
      std::snprintf(line, sizeof line, "%.9g %.9g %.9g 10 20 30\n", v.x(), v.y(), v.z());
      s += line;
    }
    return s + "3 0 1 2\n";
  }
  // binary_little_endian: a face element first (lists skipped), then the
  // vertices as double x y z and a float nx between y and z.
  std::string binary() const {
    std::string s = "ply\r\nformat binary_little_endian 1.0\r\nelement face 1\r\nproperty list uchar int vertex_indices\r\n"
                    "element vertex " + std::to_string(vertices.size()) +
                    "\r\nproperty double x\r\nproperty double y\r\nproperty float nx\r\nproperty double z\r\nend_header\r\n";
    const auto put = [&s](const void* p, size_t n) {
      // This test runs on little-endian machines only, as the bytes say.
      s.append(static_cast<const char*>(p), n);
    };
    const unsigned char three = 3;
    put(&three, 1);
    for (std::int32_t i : {0, 1, 2}) put(&i, 4);
    for (const Vec3& v : vertices) {
      const float nx = 1.0f;
      put(&v.x(), 8);
      put(&v.y(), 8);
      put(&nx, 4);
      put(&v.z(), 8);
    }
    return s;
  }
};

std::string mask_text(size_t vertex_count, size_t begin, size_t end, const std::vector<size_t>& extra = {}) {
  std::vector<char> bits(vertex_count, '0');
  for (size_t i = begin; i < end; ++i) bits[i] = '1';
  for (size_t i : extra) bits[i] = '1';
  std::string s;
  for (char b : bits) (s += b) += '\n';
  return s;
}

void expect_box(const OrientedBox& box, const Vec3& center, const Vec3& extents, double yaw, double tol = 1e-6) {
  EXPECT_TRUE(box.center.isApprox(center, tol) || (box.center - center).norm() < tol) << box.center.transpose();
  EXPECT_NEAR(box.extents.x(), extents.x(), tol);
  EXPECT_NEAR(box.extents.y(), extents.y(), tol);
  EXPECT_NEAR(box.extents.z(), extents.z(), tol);
  const Vec3 x_axis = box.axes().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), yaw, 1e-6);
  EXPECT_NEAR(box.axes().col(2).z(), 1.0, 1e-9);
}

// The reconstruction of the mask fixtures, with each object's vertex range.
struct Room {
  Ply ply;
  size_t cube_begin, cube_end, rotated_begin, rotated_end, chair_begin, chair_end;
  std::vector<size_t> stray;
};

Room make_room() {
  Room room;
  auto& v = room.ply.vertices;
  append(v, box_surface({0, 0, -0.01}, {6, 4, 0.02}, 0));  // the floor, for the footprint
  room.cube_begin = v.size();
  append(v, box_surface({1, 1, 0.5}, {1, 1, 1}, 0));
  room.cube_end = room.rotated_begin = v.size();
  append(v, box_surface({-1.5, 0.5, 0.4}, {1.2, 0.6, 0.8}, M_PI / 6));
  room.rotated_end = room.chair_begin = v.size();
  append(v, chair(1.5, -1));
  room.chair_end = v.size();
  for (const Vec3& far : {Vec3(-2.8, 1.8, 2.0), Vec3(-2.7, 1.8, 2.0), Vec3(2.9, -1.9, 0.1)}) {
    room.stray.push_back(v.size());
    v.push_back(far);
  }
  return room;
}

// Mask3D's export for the room: the chair (with stray vertices), the cube, the
// rotated box, a duplicate of the cube, a low-scoring table and a wall.
void write_mask3d(const fs::path& dir, const Room& room, const std::string& ply) {
  const size_t n = room.ply.vertices.size();
  write(dir / "scans" / "scene0001_00_vh_clean_2.ply", ply);
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_0.txt", mask_text(n, room.chair_begin, room.chair_end, room.stray));
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_1.txt", mask_text(n, room.cube_begin, room.cube_end));
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_2.txt", mask_text(n, room.rotated_begin, room.rotated_end));
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_3.txt", mask_text(n, room.cube_begin, room.cube_end - 40));
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_4.txt", mask_text(n, room.cube_begin, room.cube_end));
  write(dir / "mask3d" / "pred_mask" / "scene0001_00_5.txt", mask_text(n, 0, room.cube_begin));
  // ScanNet20 benchmark ids: 5 chair, 3 cabinet, 7 table, 1 wall.
  write(dir / "mask3d" / "scene0001_00.txt",
        "pred_mask/scene0001_00_0.txt 5 0.9\n"
        "pred_mask/scene0001_00_1.txt 3 0.8\n"
        "pred_mask/scene0001_00_2.txt 3 0.75\n"
        "pred_mask/scene0001_00_3.txt 3 0.6\n"
        "pred_mask/scene0001_00_4.txt 7 0.2\n"
        "pred_mask/scene0001_00_5.txt 1 0.95\n");
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "detections": {"scene0001_00": {
      "kind": "mask3d", "predictions": "mask3d/scene0001_00.txt", "mesh": "scans/scene0001_00_vh_clean_2.ply",
      "label_space": "scannet20", "dataset": "scannet"}}})");
}

void expect_room_objects(const graft::scene::Scene& scene) {
  ASSERT_EQ(scene.objects().size(), 3u);
  const auto& seat = scene.get_object("chair_1");
  expect_box(seat.box, {1.5, -1, 0.45}, {0.5, 0.5, 0.9}, 0);  // the stray vertices trimmed
  expect_box(scene.get_object("cabinet_1").box, {1, 1, 0.5}, {1, 1, 1}, 0);
  expect_box(scene.get_object("cabinet_2").box, {-1.5, 0.5, 0.4}, {1.2, 0.6, 0.8}, M_PI / 6);
  EXPECT_FALSE(scene.find_object("cabinet_3"));  // the duplicate, removed by NMS
  EXPECT_FALSE(scene.find_object("table_1"));    // scored 0.2, under the 0.5 threshold
  EXPECT_FALSE(scene.find_object("wall_1"));     // structure, not an object
  EXPECT_EQ(nlohmann::json::parse(seat.attributes)["score"], 0.9);
  EXPECT_FALSE(seat.normal_given);
}

TEST(Detections, Mask3dThroughTheManifestFromAnAsciiPly) {
  graft::testing::TempDir dir;
  const Room room = make_room();
  write_mask3d(dir.path(), room, room.ply.ascii());
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  ASSERT_TRUE(store->failures().empty()) << store->failures().front().message();
  const auto scene = store->get("scene0001_00");
  expect_room_objects(*scene);
  EXPECT_EQ(scene->source_format(), "detections.mask3d");
  EXPECT_EQ(scene->dataset(), "scannet");
  EXPECT_EQ(scene->perception().setting, "detected");
  EXPECT_EQ(scene->perception().detector, "mask3d");
  const auto p = nlohmann::json::parse(scene->perception().parameters);
  EXPECT_EQ(p["label_space"], "scannet20");
  EXPECT_EQ(p["score_threshold"], 0.5);
  EXPECT_EQ(p["detections"], 6);
  EXPECT_EQ(p["below_threshold"], 1);
  EXPECT_EQ(p["structure"], 1);
  EXPECT_EQ(p["duplicates"], 1);
  EXPECT_EQ(p["objects"], 3);
  // The room: the floor's 6 x 4 m footprint on 10 cm cells (61 x 41 cells
  // reach its edges), boxed with the whole reconstruction.
  ASSERT_EQ(scene->rooms().size(), 1u);
  ASSERT_TRUE(scene->rooms()[0].floor_area.has_value());
  EXPECT_NEAR(*scene->rooms()[0].floor_area, 61 * 41 * 0.01, 1e-9);
  EXPECT_EQ(scene->get_object("chair_1").room_id, scene->rooms()[0].id);

  // The native document keeps the provenance.
  const auto again = graft::scene::parse_scenes(graft::scene::to_native_json(*scene), dir / "again.json");
  ASSERT_EQ(again.scenes.size(), 1u);
  EXPECT_EQ(graft::wire::to_json(again.scenes[0].perception()), graft::wire::to_json(scene->perception()));
}

TEST(Detections, Mask3dFromABinaryPlyGivesTheSameBoxes) {
  graft::testing::TempDir dir;
  const Room room = make_room();
  write_mask3d(dir.path(), room, room.ply.binary());
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  ASSERT_TRUE(store->failures().empty()) << store->failures().front().message();
  expect_room_objects(*store->get("scene0001_00"));
}

TEST(Detections, SettingsOfTheEntryApply) {
  graft::testing::TempDir dir;
  const Room room = make_room();
  write_mask3d(dir.path(), room, room.ply.ascii());
  // Threshold 0.1 keeps the table; NMS at IoU 1 keeps the duplicate; a trim
  // gap of 5 m keeps the stray vertices in the chair's box.
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "detections": {"scene0001_00": {
      "kind": "mask3d", "predictions": "mask3d/scene0001_00.txt", "mesh": "scans/scene0001_00_vh_clean_2.ply",
      "label_space": "scannet20", "score_threshold": 0.1, "nms_iou": 1, "trim_gap": 5}}})");
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  ASSERT_TRUE(store->failures().empty()) << store->failures().front().message();
  const auto scene = store->get("scene0001_00");
  EXPECT_EQ(scene->objects().size(), 5u);
  EXPECT_TRUE(scene->find_object("table_1"));
  EXPECT_TRUE(scene->find_object("cabinet_3"));
  EXPECT_GT(scene->get_object("chair_1").box.extents.z(), 1.9);
}

TEST(Detections, PlyBytesInTheDocumentedLayout) {
  // Two vertices, float32 little-endian x y z after the header: (1, 2, 3) and (-0.5, 0, 8).
  std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n";
  const unsigned char data[] = {0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x40, 0x40,
                                0x00, 0x00, 0x00, 0xbf, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x41};
  bytes.append(reinterpret_cast<const char*>(data), sizeof data);
  const auto v = graft::scene::read_ply_vertices(bytes, "two.ply", 10);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0], Vec3(1, 2, 3));
  EXPECT_EQ(v[1], Vec3(-0.5, 0, 8));
  const auto ascii = graft::scene::read_ply_vertices(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "1 2 3\n-0.5 0 8\n", "two.ply", 10);
  EXPECT_EQ(ascii, v);
}

// What mmdetection3d's inferencer dumps (pred2dict): bottom-centre boxes in
// Depth mode, yaw from +x towards +y; labels_3d index UniDet3D's ScanNet classes.
TEST(Detections, Mmdet3dBoxesAsTheInferencerWritesThem) {
  graft::testing::TempDir dir;
  write(dir / "unidet3d" / "preds" / "scene0002_00.json",
        R"({"labels_3d": [2, 2, 4, 0, 13], "scores_3d": [0.9, 0.7, 0.3, 0.8, 0.6],
            "bboxes_3d": [[1.0, 2.0, 0.0, 0.6, 0.4, 0.8, 0.5235987755982988],
                          [1.02, 2.01, 0.0, 0.6, 0.4, 0.8, 0.5235987755982988],
                          [3.0, 3.0, 0.0, 1.0, 1.0, 0.7, 0.0],
                          [-1.0, 0.0, 0.1, 1.0, 0.5, 2.0, -1.5707963267948966],
                          [0.0, -2.0, 0.0, 0.5, 0.5, 0.5, 0.0]],
            "box_type_3d": "Depth"})");
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "detections": {"scene0002_00": {
      "kind": "mmdet3d", "predictions": "unidet3d/preds/scene0002_00.json", "label_space": "unidet3d_scannet"}}})");
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  ASSERT_TRUE(store->failures().empty()) << store->failures().front().message();
  const auto scene = store->get("scene0002_00");
  ASSERT_EQ(scene->objects().size(), 3u);  // the second chair is a duplicate, the table scores 0.3
  // Bottom centre z = 0 with height 0.8: the gravity centre is at z = 0.4.
  expect_box(scene->get_object("chair_1").box, {1, 2, 0.4}, {0.6, 0.4, 0.8}, M_PI / 6);
  expect_box(scene->get_object("cabinet_1").box, {-1, 0, 1.1}, {1.0, 0.5, 2.0}, -M_PI / 2);
  // Label 13 of UniDet3D's ScanNet list is its "showercurtrain", read as "shower curtain".
  EXPECT_TRUE(scene->find_object("shower_curtain_1"));
  EXPECT_EQ(scene->perception().detector, "mmdet3d");
  EXPECT_EQ(nlohmann::json::parse(scene->perception().parameters)["duplicates"], 1);
  EXPECT_FALSE(scene->rooms()[0].floor_area.has_value());  // no reconstruction given
}

TEST(Detections, CustomLabelsAndTheSynonymTable) {
  graft::testing::TempDir dir;
  write(dir / "p.json", R"({"labels_3d": [7], "scores_3d": [0.9], "bboxes_3d": [[0, 0, 0, 2, 1, 1, 0]]})");
  write(dir / "scenes.json", R"({"format": "graft.manifest/1", "detections": {"s": {
      "kind": "mmdet3d", "predictions": "p.json", "labels": {"7": "couch"}}}})");
  const auto store = SceneStore::load({dir / "scenes.json"}, {});
  ASSERT_TRUE(store->failures().empty()) << store->failures().front().message();
  EXPECT_TRUE(store->get("s")->has_class("sofa"));  // the vocabulary's synonyms apply as to any scene
  EXPECT_EQ(nlohmann::json::parse(store->get("s")->perception().parameters)["label_space"], "custom");
}

TEST(Detections, LabelSpacesMapTheDetectorsIds) {
  const auto scannet200 = graft::scene::named_label_space("scannet200");
  ASSERT_TRUE(scannet200);
  EXPECT_EQ(scannet200->size(), 200u);
  EXPECT_EQ(scannet200->at(2), "chair");
  EXPECT_EQ(scannet200->at(1191), "mattress");
  EXPECT_EQ(graft::scene::named_label_space("scannet20")->at(39), "otherfurniture");
  EXPECT_EQ(graft::scene::named_label_space("unidet3d_arkitscenes")->at(15), "tv_monitor");
  // ...which the vocabulary meets with the questions' "tv".
  EXPECT_EQ(graft::scene::ClassVocabulary::with_default_synonyms().fold("tv_monitor"), "tv");
  EXPECT_EQ(graft::scene::named_label_space("unidet3d_scannetpp")->size(), 84u);
  EXPECT_FALSE(graft::scene::named_label_space("coco"));
}

TEST(Detections, FitMinimumAreaYawAndIou) {
  // A 2 x 1 rectangle turned 100 degrees is reported turned 10, its sides swapped.
  const auto points = box_surface({0, 0, 1}, {2, 1, 0.5}, 100 * M_PI / 180, 0.1);
  const OrientedBox box = graft::scene::fit_gravity_aligned_box(points);
  expect_box(box, {0, 0, 1}, {1, 2, 0.5}, 10 * M_PI / 180);
  EXPECT_NEAR(graft::scene::oriented_iou(box, box), 1.0, 1e-9);
  OrientedBox half = box;
  half.center += box.axes().col(1) * 1.0;  // slid half its length along its long side
  EXPECT_NEAR(graft::scene::oriented_iou(box, half), 1.0 / 3.0, 1e-9);
  OrientedBox turned;
  turned.extents = Vec3(1, 1, 1);
  OrientedBox diamond = turned;
  diamond.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()));
  // A unit square and the same square turned 45 degrees overlap in an octagon of area 2(sqrt 2 - 1).
  const double octagon = 2 * (std::sqrt(2.0) - 1);
  EXPECT_NEAR(graft::scene::oriented_iou(turned, diamond), octagon / (2 - octagon), 1e-9);
  OrientedBox above = turned;
  above.center.z() = 1.0;
  EXPECT_EQ(graft::scene::oriented_iou(turned, above), 0.0);
}

TEST(Detections, NmsIsClassWise) {
  OrientedBox box;
  box.extents = Vec3(1, 1, 1);
  const std::vector<Detection> detections = {{"chair", 0.6, box}, {"chair", 0.9, box}, {"table", 0.5, box}};
  const auto kept = graft::scene::suppress_duplicates(detections, 0.25);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].score, 0.9);  // the higher-scoring chair, then the table of its own class
  EXPECT_EQ(kept[1].label, "table");
}

std::string failure_of(const fs::path& manifest) {
  const auto store = SceneStore::load({manifest}, {});
  EXPECT_TRUE(store->scenes().empty());
  return store->failures().empty() ? "" : store->failures().front().message();
}

TEST(Detections, MalformedFilesAreRefusedNamingFileAndLine) {
  graft::testing::TempDir dir;
  const Room room = make_room();
  write_mask3d(dir.path(), room, room.ply.ascii());
  const fs::path list = dir / "mask3d" / "scene0001_00.txt";
  const auto expect_refusal = [&](const std::string& text, const std::string& wanted) {
    write(list, text);
    const std::string message = failure_of(dir / "scenes.json");
    EXPECT_NE(message.find(wanted), std::string::npos) << message;
  };
  expect_refusal("pred_mask/scene0001_00_1.txt 3 0.8\npred_mask/scene0001_00_0.txt 5\n",
                 "scene0001_00.txt line 2: expected 'pred_mask/<file>.txt <label_id> <confidence>'");
  expect_refusal("pred_mask/scene0001_00_1.txt 3 high\n", "scene0001_00.txt line 1: field 3 ('high') is not a finite number");
  expect_refusal("pred_mask/scene0001_00_1.txt 2000 0.9\n", "scene0001_00.txt line 1: label id 2000 is not in the label space");
  expect_refusal("../../etc/passwd 3 0.9\n", "line 1: mask '../../etc/passwd': the path leaves the folder it must stay in");
  write(dir / "mask3d" / "pred_mask" / "bad.txt", "0\n1\n2\n");
  expect_refusal("pred_mask/bad.txt 3 0.9\n", "bad.txt line 3: expected 0 or 1");
  write(dir / "mask3d" / "pred_mask" / "short.txt", "0\n1\n");
  expect_refusal("pred_mask/short.txt 3 0.9\n", "mask has 2 values for the mesh's");

  write(dir / "scans" / "scene0001_00_vh_clean_2.ply", "ply\nformat binary_big_endian 1.0\nend_header\n");
  EXPECT_NE(failure_of(dir / "scenes.json").find("_vh_clean_2.ply line 2: format 'binary_big_endian' is not read"),
            std::string::npos);
  write(dir / "scans" / "scene0001_00_vh_clean_2.ply",
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
        "1 2 3\n4 five 6\n");
  EXPECT_NE(failure_of(dir / "scenes.json").find("_vh_clean_2.ply line 9: field 2 ('five') is not a finite number"),
            std::string::npos);
  write(dir / "scans" / "scene0001_00_vh_clean_2.ply",
        "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
        "end_header\n0123456789");
  EXPECT_NE(failure_of(dir / "scenes.json").find("binary data ends at byte"), std::string::npos);

  write(dir / "p.json", R"({"labels_3d": [1, 2], "scores_3d": [0.9], "bboxes_3d": [[0, 0, 0, 1, 1, 1, 0]]})");
  write(dir / "boxes.json", R"({"format": "graft.manifest/1", "detections": {"s": {
      "kind": "mmdet3d", "predictions": "p.json", "label_space": "unidet3d_scannet"}}})");
  EXPECT_NE(failure_of(dir / "boxes.json").find("p.json at /: labels_3d, scores_3d and bboxes_3d must be equally long"),
            std::string::npos) << failure_of(dir / "boxes.json");
  write(dir / "p.json", R"({"labels_3d": [1], "scores_3d": [0.9], "bboxes_3d": [[0, 0, 0, 1, -1, 1, 0]], "box_type_3d": "Depth"})");
  EXPECT_NE(failure_of(dir / "boxes.json").find("at /bboxes_3d/0/4: box size must be positive"), std::string::npos);
  write(dir / "p.json", R"({"labels_3d": [1], "scores_3d": [0.9], "bboxes_3d": [[0, 0, 0, 1, 1, 1, 0]], "box_type_3d": "Camera"})");
  EXPECT_NE(failure_of(dir / "boxes.json").find("box type 'Camera' is not read"), std::string::npos);
  write(dir / "boxes.json", R"({"format": "graft.manifest/1", "detections": {"s": {
      "kind": "mmdet3d", "predictions": "p.json", "label_space": "coco"}}})");
  EXPECT_NE(failure_of(dir / "boxes.json").find("at /detections/s/label_space: unknown label space 'coco'"),
            std::string::npos) << failure_of(dir / "boxes.json");
}

}  // namespace
