// The Spark-DSG / Hydra JSON importer: the real Hydra apartment graph from
// Spark-DSG's test resources (skipped when absent, failed under CI=true), and
// hand-made graphs for the conventions a round trip cannot catch.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scene/scene.h"
#include "scene/spark_dsg_import.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::scene::Scene;
using graft::scene::SceneStore;
using nlohmann::json;

namespace {

const fs::path kGraph = graft::testing::scenegraphs_dir() / "apartment_dsg.json";

json read_json(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

void write(const fs::path& file, const json& value) { std::ofstream(file) << value.dump(); }

TEST(SparkDsgImport, RealHydraApartmentGraph) {
  GRAFT_REQUIRE_SHARED_FOLDER(graft::testing::scenegraphs_dir());
  const json raw = read_json(kGraph);
  const auto scenes = graft::scene::load_scene_file(kGraph);
  ASSERT_EQ(scenes.size(), 1u);
  const Scene& scene = scenes[0];
  EXPECT_EQ(scene.id(), "apartment_dsg");
  EXPECT_EQ(scene.source_format(), "spark_dsg.json");
  EXPECT_EQ(scene.objects().size(), 7u);
  ASSERT_EQ(scene.rooms().size(), 1u);
  EXPECT_EQ(scene.rooms()[0].id, "R0");
  ASSERT_TRUE(scene.building().has_value());
  EXPECT_EQ(scene.building()->id, "B0");
  EXPECT_EQ(scene.frames().size(), 102u);  // the agent poses; the 185 places are not objects

  // Every object box is the file's min/max, named by its unnamed label, held
  // by the room through its place, with an estimated (not given) normal.
  size_t checked = 0;
  for (const auto& node : raw["nodes"]) {
    if (node["attributes"]["type"] != "ObjectNodeAttributes") continue;
    const auto& box = node["attributes"]["bounding_box"];
    const auto label = node["attributes"]["semantic_label"].get<int>();
    const graft::scene::ObjectNode* object = nullptr;
    for (const auto& o : scene.objects()) {
      if (json::parse(o.attributes)["name"] == node["attributes"]["name"]) object = &o;
    }
    ASSERT_NE(object, nullptr) << node["attributes"]["name"];
    EXPECT_EQ(object->label, "label_" + std::to_string(label));
    EXPECT_EQ(object->room_id, "R0");
    EXPECT_FALSE(object->normal_given);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(object->box.center[k] - object->box.extents[k] / 2, box["min"][k].get<double>(), 1e-5);
      EXPECT_NEAR(object->box.center[k] + object->box.extents[k] / 2, box["max"][k].get<double>(), 1e-5);
    }
    ++checked;
  }
  EXPECT_EQ(checked, 7u);

  for (size_t i = 1; i < scene.frames().size(); ++i) {
    EXPECT_LT(scene.frames()[i - 1].timestamp, scene.frames()[i].timestamp);
    EXPECT_EQ(scene.frames()[i].index, static_cast<int>(i));
    EXPECT_TRUE(scene.frames()[i].image_path.empty());
  }
  // The earliest agent (timestamp 3.64791 s): its position is the camera centre.
  EXPECT_NEAR(scene.frames()[0].timestamp, 3.64791, 1e-9);
  EXPECT_NEAR(scene.frames()[0].camera.center.x(), -16.04391, 1e-9);
  EXPECT_NEAR(scene.frames()[0].camera.center.z(), 2.461393, 1e-9);
}

TEST(SparkDsgImport, LabelSpaceFileBesideTheGraphNamesLabels) {
  GRAFT_REQUIRE_SHARED_FOLDER(graft::testing::scenegraphs_dir());
  graft::testing::TempDir dir;
  fs::copy_file(kGraph, dir / "apartment.json");
  write(dir / "apartment.labelspace.json",
        {{"labelspaces", {{"_l2p0", {{"5", "chair"}}}, {"_l4p0", {{"0", "living room"}}}}}});
  const auto store = SceneStore::load({dir.path()}, {});
  EXPECT_TRUE(store->failures().empty());  // the label-space file is not a scene
  const auto scene = store->get("apartment");
  EXPECT_EQ(scene->rooms()[0].label, "living room");
  size_t chairs = 0, unnamed = 0;
  for (const auto& object : scene->objects()) {
    if (json::parse(object.attributes)["semantic_label"] == 5) {
      EXPECT_EQ(object.label, "chair");
      ++chairs;
    } else {
      EXPECT_EQ(object.label.rfind("label_", 0), 0u) << object.label;
      ++unnamed;
    }
  }
  EXPECT_GT(chairs, 0u);
  EXPECT_GT(unnamed, 0u);
}

// A graph as newer Spark-DSG writes it: header, layer_keys, `dimensions`, an
// oriented box, label spaces in the metadata as nlohmann writes a std::map
// with integer keys, and the agent timestamp in its attributes.
json newer_graph() {
  return json::parse(R"json({
    "SPARK_DSG_header": {"project_name": "main", "version": {"major": 1, "minor": 1, "patch": 2}},
    "directed": false, "multigraph": false,
    "layer_keys": [{"layer": 2, "partition": 0}, {"layer": 4, "partition": 0}],
    "metadata": {"labelspaces": {"_l2p0": [[3, "sofa"]], "_l4p0": [[1, "kitchen"]]}},
    "nodes": [
      {"id": 5692549928996306944, "layer": 2, "partition": 0, "attributes": {
        "type": "ObjectNodeAttributes", "semantic_label": 3, "name": "O(0)",
        "position": [1, 2, 0.5],
        "bounding_box": {"type": "OBB", "dimensions": [2.0, 1.0, 0.8],
                         "world_P_center": [1, 2, 0.4],
                         "world_R_center": {"w": 0.7071068, "x": 0, "y": 0, "z": 0.7071068}}}},
      {"id": 5908722711110090753, "layer": 4, "partition": 0, "attributes": {
        "type": "RoomNodeAttributes", "semantic_label": 1, "position": [0, 0, 1]}},
      {"id": 6989586621679009792, "layer": 2, "partition": 97, "attributes": {
        "type": "AgentNodeAttributes", "timestamp": 2000000000, "position": [0, 0, 1.5],
        "world_R_body": {"w": 0.7071068, "x": 0, "y": 0, "z": 0.7071068}}},
      {"id": 6989586621679009793, "layer": 2, "partition": 97, "attributes": {
        "type": "AgentNodeAttributes", "timestamp": 1000000000, "position": [0, 0, 1.5],
        "world_R_body": {"w": 1, "x": 0, "y": 0, "z": 0}}}
    ],
    "edges": [{"source": 5908722711110090753, "target": 5692549928996306944, "info": {}}]
  })json");
}

TEST(SparkDsgImport, NewerFormatOrientedBoxesMetadataLabelsAndBodyFrame) {
  graft::testing::TempDir dir;
  write(dir / "flat.json", newer_graph());
  const Scene scene = graft::scene::load_scene_file(dir / "flat.json").front();
  ASSERT_EQ(scene.objects().size(), 1u);
  const auto& sofa = scene.objects()[0];
  EXPECT_EQ(sofa.id, "O0");
  EXPECT_EQ(sofa.label, "sofa");
  EXPECT_EQ(sofa.room_id, "R1");  // a direct room-object edge
  EXPECT_EQ(scene.rooms()[0].label, "kitchen");
  // OBB yawed 90 degrees: its 2 m side runs along world y.
  EXPECT_NEAR(std::abs(sofa.box.axes().col(0).y()), 1.0, 1e-6);
  EXPECT_NEAR(sofa.box.extents.x(), 2.0, 1e-12);
  EXPECT_NEAR(sofa.box.center.z(), 0.4, 1e-12);

  // Frames in timestamp order; the body looks along its x axis (ROS body
  // frame), so identity looks along world +x and the yawed one along +y, with
  // the image's "down" (OpenCV y) along world -z.
  ASSERT_EQ(scene.frames().size(), 2u);
  EXPECT_DOUBLE_EQ(scene.frames()[0].timestamp, 1.0);
  EXPECT_TRUE(scene.frames()[0].camera.optical_axis().isApprox(graft::scene::Vec3::UnitX(), 1e-9));
  EXPECT_TRUE(scene.frames()[1].camera.optical_axis().isApprox(graft::scene::Vec3::UnitY(), 1e-6));
  EXPECT_TRUE(scene.frames()[0].camera.world_from_cam_rotation.col(1).isApprox(-graft::scene::Vec3::UnitZ(), 1e-9));
  EXPECT_TRUE(scene.frames()[0].camera.world_from_cam_rotation.col(0).isApprox(-graft::scene::Vec3::UnitY(), 1e-9));
  // A point 2 m ahead of the first camera lands at the image centre.
  const auto pixel = scene.frames()[0].camera.project({2, 0, 1.5});
  ASSERT_TRUE(pixel.has_value());
  EXPECT_NEAR(pixel->x(), scene.frames()[0].camera.cx, 1e-9);
  EXPECT_NEAR(pixel->y(), scene.frames()[0].camera.cy, 1e-9);
}

TEST(SparkDsgImport, BadGraphIsListedWithItsJsonPointer) {
  graft::testing::TempDir dir;
  json graph = newer_graph();
  graph["nodes"][0]["attributes"]["bounding_box"]["dimensions"][1] = -1.0;
  write(dir / "bad.json", graph);
  json no_type = newer_graph();
  no_type["nodes"][2]["attributes"].erase("world_R_body");
  write(dir / "no_pose.json", no_type);
  const auto store = SceneStore::load({dir.path()}, {});
  EXPECT_TRUE(store->scenes().empty());
  ASSERT_EQ(store->failures().size(), 2u);
  EXPECT_EQ(store->failures()[0].json_path, "/nodes/0/attributes/bounding_box");
  EXPECT_NE(store->failures()[0].problem.find("negative"), std::string::npos);
  EXPECT_EQ(store->failures()[1].json_path, "/nodes/2/attributes/world_R_body");
}

}  // namespace
