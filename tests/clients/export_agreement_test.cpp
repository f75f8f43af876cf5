// The sample apartment written by graft-scenegen in the formats of the field
// (Matterport3D .house, Spark-DSG JSON, VSI-Bench meta + ScanNet frames via a
// manifest), loaded back: every tool, BEV reading, frame ranking and
// appearance order must come out as on the native scene, for what each
// format carries (a VSI-Bench meta has one room; a Spark-DSG graph no camera
// model; none but the native format lists visible frames, so rankings compare
// with the native scene's sets recomputed the same way).
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <utility>

#include "bev/bev.h"
#include "ego/ego.h"
#include "scenegen.h"
#include "temp_dir.h"
#include "tools/tools.h"

namespace {

namespace fs = std::filesystem;
using graft::scene::ObjectNode;
using graft::scene::Scene;
using graft::scene::ScenePtr;
using graft::scene::SceneStore;

const fs::path kSceneFile = fs::path(GRAFT_SAMPLE_DIR) / "apartment" / "scene.json";

graft::scene::StoreOptions store_options() {
  graft::scene::StoreOptions options;
  options.complete_scene = [](const Scene& scene) { return graft::ego::compute_visible_frames(scene, {}); };
  return options;
}

class ExportAgreement : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    temp_ = new graft::testing::TempDir("exports");
    native_store_ = SceneStore::load({kSceneFile}, store_options());
    graft::scene::SceneBuilder ungiven(*native_store_->get("apartment"));
    for (auto& object : ungiven.objects()) object.visible_frames_given = false;
    const Scene recomputed = std::move(ungiven).build();
    recomputed_ = new Scene(graft::scene::with_visible_frames(recomputed, graft::ego::compute_visible_frames(recomputed, {})));
    graft::scenegen::write_exports(*native_store_->get("apartment"), temp_->path());
    exports_ = SceneStore::load({*temp_ / "apartment_mp3d.house", *temp_ / "apartment_dsg.json",
                                 *temp_ / "apartment_manifest.json"},
                                store_options());
  }
  static void TearDownTestSuite() {
    delete recomputed_;
    delete temp_;
    native_store_.reset();
    exports_.reset();
  }

  const Scene& native() const { return *native_store_->get("apartment"); }

  // The imported object at the native object's place (same class, same centre).
  static const ObjectNode& counterpart(const Scene& imported, const ObjectNode& object) {
    for (const auto& candidate : imported.objects()) {
      if (candidate.label == object.label && (candidate.box.center - object.box.center).norm() < 1e-9) return candidate;
    }
    throw std::runtime_error("no counterpart of " + object.id + " in " + imported.id());
  }

  // Classes with one instance, usable by name in every format.
  std::vector<std::string> single_classes() const {
    std::vector<std::string> names;
    for (const auto& [label, count] : native().class_counts())
      if (count == 1) names.push_back(label);
    return names;
  }
  // Those single-instance classes, without the ones stacked on another (a tv
  // on its stand): direction questions need apart positions on the floor plane.
  std::vector<std::string> apart_classes() const {
    std::vector<std::string> names;
    for (const auto& name : single_classes()) {
      const auto p = native().single_instance(name).box.center.head<2>();
      const bool apart = std::all_of(names.begin(), names.end(), [&](const std::string& other) {
        return (native().single_instance(other).box.center.head<2>() - p).norm() > 0.3;
      });
      if (apart) names.push_back(name);
    }
    return names;
  }

  void expect_same_geometry_answers(const Scene& imported) const {
    SCOPED_TRACE(imported.id());
    const auto native_counts = graft::tools::count(native(), std::nullopt).classes;
    const auto imported_counts = graft::tools::count(imported, std::nullopt).classes;
    ASSERT_EQ(native_counts.size(), imported_counts.size());
    for (size_t i = 0; i < native_counts.size(); ++i) {
      EXPECT_EQ(native_counts[i].label, imported_counts[i].label);
      EXPECT_EQ(native_counts[i].count, imported_counts[i].count);
    }
    for (const auto& object : native().objects()) {
      const auto a = graft::tools::size(native(), object.id);
      const auto b = graft::tools::size(imported, counterpart(imported, object).id);
      EXPECT_NEAR(a.width, b.width, 1e-9) << object.id;
      EXPECT_NEAR(a.depth, b.depth, 1e-9) << object.id;
      EXPECT_NEAR(a.height, b.height, 1e-9) << object.id;
    }
    const auto classes = native().class_counts();
    for (size_t i = 0; i < classes.size(); ++i) {
      for (size_t j = i + 1; j < classes.size(); ++j) {
        const auto a = graft::tools::distance(native(), classes[i].first, classes[j].first);
        const auto b = graft::tools::distance(imported, classes[i].first, classes[j].first);
        EXPECT_NEAR(a.distance, b.distance, 1e-9) << classes[i].first << " / " << classes[j].first;
      }
    }
    const auto singles = apart_classes();
    ASSERT_GE(singles.size(), 4u);
    for (size_t i = 0; i + 2 < singles.size(); ++i) {
      graft::bev::RelativeDirectionRequest request;
      request.standing = singles[i];
      request.facing = singles[i + 1];
      request.target = singles[i + 2];
      request.width = 160;  // small canvases: only the readings are compared
      request.height = 128;
      const auto a = graft::bev::render_relative_direction(native(), request, {}).reading;
      const auto b = graft::bev::render_relative_direction(imported, request, {}).reading;
      EXPECT_NEAR(a.angle_deg, b.angle_deg, 1e-6);
      EXPECT_EQ(a.hard, b.hard);
    }
    graft::bev::RouteRequest route;
    route.start = singles[0];
    route.facing = singles[1];
    route.waypoints = {singles[2]};
    route.target = singles[3];
    route.width = 160;
    route.height = 128;
    const auto a = graft::bev::render_route(native(), route, {});
    const auto b = graft::bev::render_route(imported, route, {});
    ASSERT_EQ(a.turns.size(), b.turns.size());
    for (size_t i = 0; i < a.turns.size(); ++i) {
      EXPECT_EQ(a.turns[i].turn, b.turns[i].turn);
      EXPECT_NEAR(a.turns[i].angle_deg, b.turns[i].angle_deg, 1e-6);
    }
  }

  void expect_same_ranking_and_order(const Scene& imported) const {
    SCOPED_TRACE(imported.id());
    ASSERT_EQ(imported.frames().size(), recomputed_->frames().size());
    for (const auto& name : single_classes()) {
      const auto a = graft::ego::rank_frames(*recomputed_, graft::ego::resolve_targets(*recomputed_, {name}, {}), {});
      const auto b = graft::ego::rank_frames(imported, graft::ego::resolve_targets(imported, {name}, {}), {});
      ASSERT_EQ(a.frames.size(), b.frames.size()) << name;
      for (size_t i = 0; i < a.frames.size(); ++i) {
        EXPECT_EQ(a.frames[i].position, b.frames[i].position) << name;
        EXPECT_NEAR(a.frames[i].score, b.frames[i].score, 1e-6) << name;
      }
    }
    const auto singles = single_classes();
    const auto a = graft::ego::appearance_order(*recomputed_, singles, {});
    const auto b = graft::ego::appearance_order(imported, singles, {});
    ASSERT_EQ(a.classes.size(), b.classes.size());
    for (size_t i = 0; i < a.classes.size(); ++i) {
      EXPECT_EQ(a.classes[i].query, b.classes[i].query);
      EXPECT_EQ(a.classes[i].first_position, b.classes[i].first_position);
    }
  }

  static graft::testing::TempDir* temp_;
  static std::shared_ptr<const SceneStore> native_store_, exports_;
  static Scene* recomputed_;
};

graft::testing::TempDir* ExportAgreement::temp_ = nullptr;
std::shared_ptr<const SceneStore> ExportAgreement::native_store_, ExportAgreement::exports_;
Scene* ExportAgreement::recomputed_ = nullptr;

TEST_F(ExportAgreement, EveryExportLoads) {
  EXPECT_TRUE(exports_->failures().empty()) << exports_->failures().front().message();
  EXPECT_EQ(exports_->get("apartment_mp3d")->source_format(), "mp3d.house");
  EXPECT_EQ(exports_->get("apartment_dsg")->source_format(), "spark_dsg.json");
  EXPECT_EQ(exports_->get("apartment_scannet")->source_format(), "vsibench.meta");
}

TEST_F(ExportAgreement, Matterport3D) {
  const Scene& house = *exports_->get("apartment_mp3d");
  expect_same_geometry_answers(house);
  expect_same_ranking_and_order(house);
  const auto a = graft::tools::room(native(), std::nullopt);
  const auto b = graft::tools::room(house, std::nullopt);
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (size_t i = 0; i < a.rooms.size(); ++i) {
    EXPECT_EQ(a.rooms[i].label, b.rooms[i].label);
    EXPECT_NEAR(a.rooms[i].floor_area, b.rooms[i].floor_area, 1e-9);
  }
  EXPECT_NEAR(a.total_floor_area, b.total_floor_area, 1e-9);
}

TEST_F(ExportAgreement, ScanNetFramesThroughAManifest) {
  const Scene& scannet = *exports_->get("apartment_scannet");
  expect_same_geometry_answers(scannet);
  expect_same_ranking_and_order(scannet);  // poses undo the export's axis alignment
}

TEST_F(ExportAgreement, SparkDsg) {
  const Scene& dsg = *exports_->get("apartment_dsg");
  expect_same_geometry_answers(dsg);
  const auto a = graft::tools::room(native(), std::nullopt);
  const auto b = graft::tools::room(dsg, std::nullopt);
  ASSERT_EQ(a.rooms.size(), b.rooms.size());
  for (size_t i = 0; i < a.rooms.size(); ++i) EXPECT_EQ(a.rooms[i].label, b.rooms[i].label);
  // The agents are the frames' poses (the camera model is the importer's nominal one).
  ASSERT_EQ(dsg.frames().size(), native().frames().size());
  for (size_t i = 0; i < dsg.frames().size(); ++i) {
    EXPECT_TRUE(dsg.frames()[i].camera.center.isApprox(native().frames()[i].camera.center, 1e-9));
    EXPECT_TRUE(dsg.frames()[i].camera.world_from_cam_rotation.isApprox(
        native().frames()[i].camera.world_from_cam_rotation, 1e-9));
  }
}

}  // namespace
