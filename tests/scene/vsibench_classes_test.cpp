// The VSI-Bench importer on hand-written meta documents: spellings that fold
// alike are one class with unique ids, and repeated boxes are dropped by
// content, across spellings and at scale.
#include <gtest/gtest.h>

#include <set>

#include "scene/scene.h"
#include "scene/scene_documents.h"

namespace {

using nlohmann::json;

json box(double x, double y, double yaw = 0.0) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {{"centroid", {x, y, 0.4}},
          {"axesLengths", {0.5, 0.6, 0.8}},
          {"normalizedAxes", {c, s, 0, -s, c, 0, 0, 0, 1}}};
}

graft::scene::Scene import_one(const json& object_bbox) {
  const json document = {{"scene_a", {{"room_size", 20.0}, {"object_bbox", object_bbox}}}};
  const auto parsed = graft::scene::parse_scenes(document, "test_meta_info.json");
  EXPECT_TRUE(parsed.failures.empty()) << (parsed.failures.empty() ? "" : parsed.failures[0].message());
  EXPECT_EQ(parsed.scenes.size(), 1u);
  graft::scene::Scene scene = parsed.scenes.at(0);
  scene = graft::scene::with_vocabulary(scene, nullptr);
  return scene;
}

std::vector<std::string> ids_of(const graft::scene::Scene& scene) {
  std::vector<std::string> ids;
  for (const auto& object : scene.objects()) ids.push_back(object.id);
  return ids;
}

}  // namespace

TEST(VsiBenchClasses, SpellingsDifferingInCaseAreOneClassWithUniqueIds) {
  const graft::scene::Scene scene = import_one({{"chair", {box(1, 1), box(2, 1)}},
                                                {"Chair", {box(3, 1)}},
                                                {"CHAIRS", {box(4, 1), box(5, 1)}},
                                                {"table", {box(1, 3)}}});
  const std::vector<std::string> ids = ids_of(scene);
  ASSERT_EQ(ids.size(), 6u);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size()) << "ids repeat";
  std::set<std::string> chair_ids;
  for (const auto& object : scene.objects()) {
    if (object.class_key == "chair") chair_ids.insert(object.id);
  }
  EXPECT_EQ(chair_ids, (std::set<std::string>{"chair_1", "chair_2", "chair_3", "chair_4", "chair_5"}));
  EXPECT_EQ(scene.instances_of("chair").size(), 5u);
  EXPECT_EQ(scene.instances_of("Chair").size(), 5u);
  EXPECT_EQ(scene.get_object("table_1").label, "table");
  for (const std::string& id : chair_ids) EXPECT_NO_THROW(scene.get_object(id)) << id;
}

TEST(VsiBenchClasses, OneSpellingKeepsItsListPositionsAsIds) {
  // The repeated box drops out; the ids after it keep their list positions.
  const graft::scene::Scene scene = import_one({{"printer", {box(1, 1), box(1, 1), box(2, 2)}}});
  EXPECT_EQ(ids_of(scene), (std::vector<std::string>{"printer_1", "printer_3"}));
}

TEST(VsiBenchClasses, RepeatedBoxesDropAcrossSpellingsButNotAcrossClasses) {
  const graft::scene::Scene scene = import_one({{"chair", {box(1, 1), box(2, 1, 0.3)}},
                                                {"Chair", {box(2, 1, 0.3), box(2, 1, 0.31)}},
                                                {"stool", {box(1, 1)}}});
  EXPECT_EQ(scene.instances_of("chair").size(), 3u);  // (2, 1, 0.3) listed twice is one chair
  EXPECT_EQ(scene.instances_of("stool").size(), 1u);  // the same box under another class stays
  const std::vector<std::string> ids = ids_of(scene);
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size()) << "ids repeat";
}

TEST(VsiBenchClasses, ManyRepeatsOfManyBoxes) {
  json boxes = json::array();
  for (int i = 0; i < 4000; ++i) boxes.push_back(box(0.01 * i, 0.02 * i, 0.001 * i));
  for (int i = 0; i < 4000; ++i) boxes.push_back(box(0.01 * i, 0.02 * i, 0.001 * i));
  const graft::scene::Scene scene = import_one({{"chair", boxes}});
  ASSERT_EQ(scene.objects().size(), 4000u);
  EXPECT_EQ(scene.objects().back().id, "chair_4000");
}
