// The five tools on a hand-built scene with known answers, and every error.
#include <gtest/gtest.h>

#include <utility>

#include "test_scene.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::tools {
namespace {

using testing::error_of;
using testing::kitchen_scene;

class ToolsTest : public ::testing::Test {
 protected:
  scene::Scene scene = kitchen_scene();
};

TEST_F(ToolsTest, CountEveryClass) {
  const CountResult all = count(scene, std::nullopt);
  ASSERT_EQ(all.classes.size(), 6u);
  std::map<std::string, int> counts;
  for (const ClassCount& c : all.classes) counts[c.label] = c.count;
  EXPECT_EQ(counts.at("chair"), 3);
  EXPECT_EQ(counts.at("table"), 1);
  EXPECT_EQ(counts.at("TV"), 1);
  EXPECT_EQ(counts.at("Trash_Can"), 1);
  EXPECT_EQ(counts.at("cup"), 4);  // the declared count, not the one box
  EXPECT_TRUE(std::is_sorted(all.classes.begin(), all.classes.end(),
                             [](const ClassCount& x, const ClassCount& y) { return x.label < y.label; }));
}

TEST_F(ToolsTest, CountOneClassFoldsSpellingAndSynonyms) {
  const CountResult chairs = count(scene, std::string("Chairs"));
  ASSERT_EQ(chairs.classes.size(), 1u);
  EXPECT_EQ(chairs.classes[0].label, "chair");
  EXPECT_EQ(chairs.classes[0].count, 3);
  EXPECT_EQ(chairs.classes[0].instance_ids, (std::vector<std::string>{"chair_1", "chair_2", "chair_3"}));
  EXPECT_EQ(count(scene, std::string("television")).classes[0].count, 1);
  EXPECT_EQ(count(scene, std::string("trash bins")).classes[0].instance_ids,
            std::vector<std::string>{"bin_1"});
}

TEST_F(ToolsTest, CountUnknownClassIsNotFoundListingClasses) {
  const Error e = error_of([&] { count(scene, std::string("piano")); });
  EXPECT_EQ(e.kind(), ErrorKind::NotFound);
  EXPECT_NE(std::string(e.what()).find("'piano'"), std::string::npos);
  EXPECT_EQ(graft::wire::to_json(e.details())["classes"].size(), 6u);
}

TEST_F(ToolsTest, SizeOfASingleInstanceClassOrAnObjectId) {
  const SizeResult table = size(scene, "table");
  EXPECT_EQ(table.object_id, "table_1");
  EXPECT_DOUBLE_EQ(table.width, 1.6);
  EXPECT_DOUBLE_EQ(table.depth, 0.9);
  EXPECT_DOUBLE_EQ(table.height, 0.75);
  EXPECT_DOUBLE_EQ(table.longest, 1.6);
  const SizeResult chair = size(scene, "chair_3");
  EXPECT_EQ(chair.label, "chair");
  EXPECT_DOUBLE_EQ(chair.longest, 0.9);  // the height
}

TEST_F(ToolsTest, SizeOfAClassWithSeveralInstancesListsTheIds) {
  const Error e = error_of([&] { size(scene, "chair"); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_EQ(graft::wire::to_json(e.details())["instance_ids"], nlohmann::json({"chair_1", "chair_2", "chair_3"}));
  EXPECT_EQ(error_of([&] { size(scene, "piano"); }).kind(), ErrorKind::NotFound);
}

TEST_F(ToolsTest, DistanceIsTheMinimumOverInstancePairs) {
  const DistanceResult d = distance(scene, "table", "chair");
  EXPECT_NEAR(d.distance, 0.3, 1e-12);
  EXPECT_EQ(d.object_a, "table_1");
  EXPECT_EQ(d.object_b, "chair_1");
  EXPECT_NEAR(d.point_a.x(), 2.8, 1e-12);
  EXPECT_NEAR(d.point_b.x(), 3.1, 1e-12);
  EXPECT_NEAR((d.point_a - d.point_b).norm(), d.distance, 1e-12);
  // Every other pair is at least as far, checked against the geometry directly.
  for (const char* chair : {"chair_2", "chair_3"}) {
    EXPECT_GT(geometry::box_distance(scene.get_object("table_1").box, scene.get_object(chair).box).distance,
              d.distance);
  }
  // Swapping the arguments swaps the sides.
  const DistanceResult swapped = distance(scene, "chairs", "table");
  EXPECT_NEAR(swapped.distance, 0.3, 1e-12);
  EXPECT_EQ(swapped.object_a, "chair_1");
}

TEST_F(ToolsTest, DistanceFaceToFaceAndTouching) {
  EXPECT_NEAR(distance(scene, "table", "sofa").distance, 4.0 - 2.45, 1e-12);
  const DistanceResult cup = distance(scene, "cup", "table");
  EXPECT_EQ(cup.distance, 0.0);  // standing on it
  EXPECT_TRUE(scene.get_object("table_1").box.contains(cup.point_a, 1e-12));
}

TEST_F(ToolsTest, DistanceWithinOneClassUsesDistinctInstances) {
  const DistanceResult d = distance(scene, "chair", "chair");
  EXPECT_NE(d.object_a, d.object_b);
  const auto& c1 = scene.get_object("chair_1").box;
  const auto& c2 = scene.get_object("chair_2").box;
  const auto& c3 = scene.get_object("chair_3").box;
  const double expected = std::min({geometry::box_distance(c1, c2).distance,
                                    geometry::box_distance(c1, c3).distance,
                                    geometry::box_distance(c2, c3).distance});
  EXPECT_DOUBLE_EQ(d.distance, expected);
  EXPECT_GT(d.distance, 1.0);
}

TEST_F(ToolsTest, DistanceAcceptsObjectIds) {
  const DistanceResult d = distance(scene, "table", "chair_2");
  EXPECT_EQ(d.object_b, "chair_2");
  EXPECT_NEAR(d.distance, std::hypot(1.2 - 0.75, 1.55 - 0.75), 1e-12);
}

TEST_F(ToolsTest, DistanceErrors) {
  const Error unknown = error_of([&] { distance(scene, "table", "piano"); });
  EXPECT_EQ(unknown.kind(), ErrorKind::NotFound);
  EXPECT_TRUE(graft::wire::to_json(unknown.details())["classes"].is_array());
  const Error same = error_of([&] { distance(scene, "table", "tables"); });
  EXPECT_EQ(same.kind(), ErrorKind::BadArgument);
  EXPECT_EQ(graft::wire::to_json(same.details())["object_id"], "table_1");
}

TEST_F(ToolsTest, ProximityRanksByClosestDistance) {
  const ProximityResult p = proximity(scene, "table", {"sofa", "chair", "cup", "tv"});
  ASSERT_EQ(p.ranking.size(), 4u);
  EXPECT_EQ(p.ranking[0].candidate, "cup");
  EXPECT_EQ(p.ranking[1].candidate, "chair");
  EXPECT_EQ(p.ranking[2].candidate, "tv");
  EXPECT_EQ(p.ranking[3].candidate, "sofa");
  EXPECT_EQ(p.nearest, "cup");
  EXPECT_EQ(p.farthest, "sofa");
  EXPECT_NEAR(p.ranking[1].closest.distance, 0.3, 1e-12);
  EXPECT_NEAR(p.ranking[2].closest.distance, std::sqrt(1.05 * 1.05 + 0.95 * 0.95 + 0.1 * 0.1), 1e-12);
  EXPECT_EQ(p.ranking[1].closest.object_b, "chair_1");
}

TEST_F(ToolsTest, ProximityErrors) {
  EXPECT_EQ(error_of([&] { proximity(scene, "table", {}); }).kind(), ErrorKind::BadArgument);
  EXPECT_EQ(error_of([&] { proximity(scene, "table", {"sofa", "piano"}); }).kind(), ErrorKind::NotFound);
  EXPECT_EQ(error_of([&] { proximity(scene, "piano", {"sofa"}); }).kind(), ErrorKind::NotFound);
}

TEST_F(ToolsTest, RoomPrefersPolygonThenGivenAreaThenBox) {
  const RoomResult kitchen = room(scene, std::string("kitchen"));
  ASSERT_EQ(kitchen.rooms.size(), 1u);
  EXPECT_DOUBLE_EQ(kitchen.rooms[0].floor_area, 19.0);
  EXPECT_EQ(kitchen.rooms[0].area_source, "polygon");
  EXPECT_DOUBLE_EQ(kitchen.rooms[0].width, 4.0);
  EXPECT_DOUBLE_EQ(kitchen.rooms[0].depth, 5.0);
  EXPECT_DOUBLE_EQ(kitchen.rooms[0].height, 2.6);
  EXPECT_DOUBLE_EQ(kitchen.total_floor_area, 19.0);

  const RoomResult all = room(scene, std::nullopt);
  ASSERT_EQ(all.rooms.size(), 3u);
  EXPECT_EQ(all.rooms[1].room_id, "hall");
  EXPECT_EQ(all.rooms[1].area_source, "box");
  EXPECT_DOUBLE_EQ(all.rooms[1].floor_area, 9.0);
  EXPECT_EQ(all.rooms[2].area_source, "given");
  EXPECT_DOUBLE_EQ(all.rooms[2].floor_area, 12.5);
  EXPECT_DOUBLE_EQ(all.total_floor_area, 19.0 + 9.0 + 12.5);
}

TEST_F(ToolsTest, RoomErrors) {
  const Error unknown = error_of([&] { room(scene, std::string("garage")); });
  EXPECT_EQ(unknown.kind(), ErrorKind::NotFound);
  EXPECT_EQ(graft::wire::to_json(unknown.details())["rooms"], nlohmann::json({"kitchen", "hall", "attic"}));
  scene::SceneBuilder roomless(scene);
  roomless.rooms().clear();
  for (auto& object : roomless.objects()) object.room_id.clear();
  const scene::Scene without_rooms = std::move(roomless).build();
  EXPECT_EQ(error_of([&] { room(without_rooms, std::nullopt); }).kind(), ErrorKind::NotFound);
}

}  // namespace
}  // namespace graft::tools
