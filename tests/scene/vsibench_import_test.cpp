// The VSI-Bench meta importer on the real shared data (skipped when absent,
// failed under CI=true: see shared_data.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "scene/scene.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;

namespace {

const fs::path kMetaDir = graft::testing::vsibench_dir() / "meta";

#define SKIP_WITHOUT_SHARED_DATA() GRAFT_REQUIRE_SHARED_FOLDER(kMetaDir)

TEST(VsiBenchImport, LoadsAll288Scenes) {
  SKIP_WITHOUT_SHARED_DATA();
  const auto store = graft::scene::SceneStore::load({kMetaDir}, {});
  EXPECT_TRUE(store->failures().empty());
  EXPECT_EQ(store->scenes().size(), 288u);
  const auto arkit = store->get("41069025");
  EXPECT_EQ(arkit->source_format(), "vsibench.meta");
  EXPECT_EQ(arkit->dataset(), "arkitscenes");
  const auto scannet = store->get("scene0207_02");
  ASSERT_EQ(scannet->rooms().size(), 1u);
  ASSERT_TRUE(scannet->rooms()[0].floor_area.has_value());
  for (const auto& object : scannet->objects()) EXPECT_EQ(object.room_id, "room_0");
}

// The meta file lists each box's axis-aligned min/max: our rotation (the
// transpose of the row-major axes) must reproduce them exactly.
TEST(VsiBenchImport, BoxAxesFollowTheRowsAreAxesConvention) {
  SKIP_WITHOUT_SHARED_DATA();
  const fs::path file = kMetaDir / "scannet_meta_info_val.json";
  std::ifstream in(file);
  const auto raw = nlohmann::json::parse(in);
  const auto scenes = graft::scene::load_scene_file(file);
  size_t checked = 0;
  for (const auto& scene : scenes) {
    std::map<std::string, int> seen;
    for (const auto& object : scene.objects()) {
      const auto& box_json = raw[scene.id()]["object_bbox"][object.label][seen[object.label]++];
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
      for (const auto& c : object.box.corners()) {
        lo = lo.cwiseMin(c);
        hi = hi.cwiseMax(c);
      }
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(lo[k], box_json["min"][k].get<double>(), 1e-6) << scene.id() << " " << object.id;
        ASSERT_NEAR(hi[k], box_json["max"][k].get<double>(), 1e-6) << scene.id() << " " << object.id;
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

TEST(VsiBenchImport, UsesDeclaredCountsAndFloorArea) {
  SKIP_WITHOUT_SHARED_DATA();
  const fs::path file = kMetaDir / "scannet_meta_info_val.json";
  std::ifstream in(file);
  const auto raw = nlohmann::json::parse(in);
  const auto store = graft::scene::SceneStore::load({file}, {});
  for (const auto& [id, scene] : store->scenes()) {
    EXPECT_DOUBLE_EQ(*scene->rooms()[0].floor_area, raw[id]["room_size"].get<double>());
    for (const auto& [label, count] : raw[id]["object_counts"].items()) {
      EXPECT_EQ(scene->count_of(graft::scene::ClassVocabulary::fold_spelling(label)),
                count.get<int>())
          << id << " " << label;
    }
  }
}

TEST(VsiBenchImport, OneBadSceneInAFileDoesNotStopTheOthers) {
  SKIP_WITHOUT_SHARED_DATA();
  std::ifstream in(kMetaDir / "arkitscenes_meta_info_val.json");
  auto raw = nlohmann::json::parse(in);
  const std::string victim = raw.begin().key();
  raw[victim]["room_size"] = -3;
  const graft::testing::TempDir dir("vsibench-bad");
  const fs::path tmp = dir / "bad_meta_info.json";
  std::ofstream(tmp) << raw.dump();
  const auto parsed = graft::scene::read_scene_file(tmp);
  EXPECT_EQ(parsed.scenes.size(), raw.size() - 1);
  ASSERT_EQ(parsed.failures.size(), 1u);
  EXPECT_EQ(parsed.failures[0].json_path, "/" + victim + "/room_size");
}

}  // namespace
