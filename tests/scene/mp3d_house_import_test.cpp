// The Matterport3D .house importer: the real house file (skipped when absent,
// failed under CI=true) and a hand-made house whose records follow the
// house_segmentations documentation, for the conventions a round trip cannot
// catch (radii as half-extents, world-to-camera OpenGL extrinsics,
// bottom-left image origin, floor area from the floor polygon).
#include <gtest/gtest.h>

#include <filesystem>
#include <algorithm>
#include <fstream>

#include "scene/mp3d_house_import.h"
#include "scene/scene.h"
#include "wire/wire.h"
#include "shared_data.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::scene::Scene;
using graft::scene::SceneFormatError;
using graft::scene::SceneStore;
using graft::scene::Vec3;

namespace {

const fs::path kHouse = graft::testing::scenegraphs_dir() / "example_mp3d_scene.house";

const graft::scene::ObjectNode& object(const Scene& scene, const std::string& id) {
  return scene.get_object(id);
}

TEST(Mp3dHouseImport, RealHouseFile) {
  GRAFT_REQUIRE_SHARED_FOLDER(graft::testing::scenegraphs_dir());
  const auto store = SceneStore::load({graft::testing::scenegraphs_dir()}, {});
  EXPECT_TRUE(store->failures().empty()) << store->failures().front().message();
  const auto scene = store->get("example_mp3d_scene");
  EXPECT_EQ(scene->source_format(), "mp3d.house");
  EXPECT_EQ(scene->objects().size(), 187u);
  ASSERT_EQ(scene->rooms().size(), 10u);
  ASSERT_EQ(scene->floors().size(), 1u);
  ASSERT_TRUE(scene->building().has_value());
  EXPECT_TRUE(scene->frames().empty());  // this house file lists no I records

  // Region codes: R 0 is 'b', R 1 'a', R 9 'k'.
  EXPECT_EQ(scene->rooms()[0].label, "bedroom");
  EXPECT_EQ(scene->rooms()[1].label, "bathroom");
  EXPECT_EQ(scene->rooms()[9].label, "kitchen");
  for (const auto& room : scene->rooms()) EXPECT_EQ(room.floor_id, "level_0");

  // The bathroom's floor is an 8-vertex polygon of 8.50 m^2 inside a 12.32 m^2 box.
  const auto& bathroom = scene->rooms()[1];
  EXPECT_EQ(bathroom.polygon.size(), 8u);
  ASSERT_TRUE(bathroom.floor_area.has_value());
  EXPECT_NEAR(*bathroom.floor_area, 8.5027, 1e-3);
  EXPECT_NEAR(bathroom.box.extents.x() * bathroom.box.extents.y(), 12.3193, 1e-3);

  // O 0: centre (-8.86568 2.73879 1.28177), axes (0 1 0) and (1 -0 0),
  // radii 2.29591 2.29455 1.29074, category 0 = "wall" / mpcat40 "wall".
  const auto& wall = object(*scene, "object_0");
  EXPECT_EQ(wall.label, "wall");
  EXPECT_EQ(nlohmann::json::parse(wall.attributes)["mpcat40"], "wall");
  EXPECT_EQ(wall.room_id, "region_0");
  EXPECT_FALSE(wall.normal_given);
  EXPECT_NEAR(wall.box.extents.x(), 2 * 2.29591, 1e-9);
  EXPECT_NEAR(wall.box.extents.z(), 2 * 1.29074, 1e-9);
  EXPECT_TRUE(wall.box.axes().col(0).isApprox(Vec3(0, 1, 0), 1e-9));
  EXPECT_TRUE(wall.box.axes().col(1).isApprox(Vec3(1, 0, 0), 1e-9));
  // O 2's category 1613 is raw "room#divider" ('#' for space), mpcat40 "misc".
  EXPECT_EQ(object(*scene, "object_2").label, "room divider");
  EXPECT_EQ(nlohmann::json::parse(object(*scene, "object_2").attributes)["mpcat40"], "misc");
  const auto mpcat40_cushions =
      std::count_if(scene->objects().begin(), scene->objects().end(),
                    [](const auto& o) { return nlohmann::json::parse(o.attributes)["mpcat40"] == "cushion"; });
  EXPECT_EQ(mpcat40_cushions, 16);
}

// A house in the documented record layout. The one camera stands at
// (1, 2, 1.5) looking along world +x, level: as GAPS writes it, a world-to-
// camera matrix for a camera looking down its -z with y up, and the principal
// point measured from the bottom-left corner (cy = 200 of 480 rows).
const char* kHandMadeHouse =
    "ASCII 1.1\n"
    "H  test_house -  1 0 4 1 0 1 2 1 0 1  0 0 0 0 0  0 0 0  4 4 3  0 0 0 0 0\n"
    "L  0  1  -  2 2 0  0 0 0  4 4 3  0 0 0 0 0\n"
    "R  0 0  0 0  k  2 2 0  0 0 0  4 4 3  3  0 0 0 0\n"
    "S  0 0  0  F  1 1 0  0 0 1  0 0 0  4 4 0  0 0 0 0 0\n"
    "V  0 0  F  0 0 0  0 0 1  0 0 0\n"
    "V  1 0  F  2 0 0  0 0 1  0 0 0\n"
    "V  2 0  F  2 2 0  0 0 1  0 0 0\n"
    "V  3 0  F  0 2 0  0 0 1  0 0 0\n"
    "I  0 -1  pano 1 0  0 -1 0 2  0 0 1 -1.5  -1 0 0 1  0 0 0 1  500 0 320  0 500 200  0 0 1"
    "  640 480  1 2 1.5  0 0 0 0 0\n"
    "C  0  5 kitchen#table  7 table  0 0 0 0 0\n"
    "C  1  6 stool  8 chair  0 0 0 0 0\n"
    "O  0 0 0  3 2 0.4  0.6 0.8 0  -0.8 0.6 0  0.5 0.25 0.4  0 0 0 0 0 0 0 0\n";

fs::path write_house(const graft::testing::TempDir& dir, const std::string& text,
                     const std::string& name = "house.house") {
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(Mp3dHouseImport, HandMadeHouseConventions) {
  graft::testing::TempDir dir;
  const Scene scene = graft::scene::load_scene_file(write_house(dir, kHandMadeHouse)).front();
  EXPECT_EQ(scene.id(), "test_house");
  ASSERT_EQ(scene.rooms().size(), 1u);
  EXPECT_EQ(scene.rooms()[0].label, "kitchen");
  // The floor polygon is 2 m x 2 m although the region's box is 4 m x 4 m.
  EXPECT_NEAR(*scene.rooms()[0].floor_area, 4.0, 1e-12);

  // Radii are half-extents; the axes are the box's first two columns.
  const auto& table = scene.get_object("object_0");
  EXPECT_EQ(table.label, "kitchen table");
  EXPECT_EQ(nlohmann::json::parse(table.attributes)["mpcat40"], "table");
  EXPECT_TRUE(table.box.extents.isApprox(Vec3(1.0, 0.5, 0.8), 1e-12));
  EXPECT_TRUE(table.box.axes().col(0).isApprox(Vec3(0.6, 0.8, 0), 1e-12));
  EXPECT_TRUE(table.box.axes().col(2).isApprox(Vec3(0, 0, 1), 1e-12));

  ASSERT_EQ(scene.frames().size(), 1u);
  const auto& camera = scene.frames()[0].camera;
  EXPECT_TRUE(camera.center.isApprox(Vec3(1, 2, 1.5), 1e-12));
  EXPECT_TRUE(camera.optical_axis().isApprox(Vec3(1, 0, 0), 1e-12));
  EXPECT_EQ(camera.width, 640);
  EXPECT_DOUBLE_EQ(camera.cy, 480 - 200);
  // 2 m ahead and 0.2 m up: 50 px above the centre row; 0.2 m to the left
  // (world +y when looking along +x): 50 px left of cx.
  const auto up = camera.project({3, 2, 1.7});
  ASSERT_TRUE(up.has_value());
  EXPECT_NEAR(up->x(), 320, 1e-9);
  EXPECT_NEAR(up->y(), 280 - 50, 1e-9);
  const auto left = camera.project({3, 2.2, 1.5});
  ASSERT_TRUE(left.has_value());
  EXPECT_NEAR(left->x(), 320 - 50, 1e-9);
}

TEST(Mp3dHouseImport, BadRecordsAreRefusedWithTheirLine) {
  graft::testing::TempDir dir;
  std::string bad_number = kHandMadeHouse;
  bad_number.replace(bad_number.find("0.5 0.25 0.4"), 12, "0.5 zero 0.4");
  std::string bad_region = kHandMadeHouse;
  bad_region.replace(bad_region.find("O  0 0 0"), 8, "O  0 7 0");
  std::string bad_axes = kHandMadeHouse;
  bad_axes.replace(bad_axes.find("-0.8 0.6 0"), 10, "0.6 0.8 0.");
  write_house(dir, bad_number, "a.house");
  write_house(dir, bad_region, "b.house");
  write_house(dir, bad_axes, "c.house");
  write_house(dir, "ASCII 1.1\nQ 1 2 3\n", "d.house");
  const auto store = SceneStore::load({dir.path()}, {});
  EXPECT_TRUE(store->scenes().empty());
  ASSERT_EQ(store->failures().size(), 4u);
  const auto& failures = store->failures();
  EXPECT_EQ(failures[0].line, 13u);
  EXPECT_NE(failures[0].problem.find("('zero') is not a finite number"), std::string::npos);
  EXPECT_EQ(failures[1].line, 13u);
  EXPECT_NE(failures[1].problem.find("unknown region 7"), std::string::npos);
  EXPECT_EQ(failures[2].line, 13u);
  EXPECT_NE(failures[2].problem.find("not orthonormal"), std::string::npos);
  EXPECT_EQ(failures[3].line, 2u);
  EXPECT_NE(failures[3].message().find("line 2"), std::string::npos);
  EXPECT_EQ(graft::wire::to_json(failures[3])["line"], 2);
}

TEST(Mp3dHouseImport, RecordCountIsBounded) {
  graft::testing::TempDir dir;
  const fs::path file = write_house(dir, kHandMadeHouse);
  graft::json_input::Limits limits;
  limits.max_array_items = 5;
  try {
    graft::scene::read_scene_file(file, limits);
    FAIL() << "a house longer than the record limit was read";
  } catch (const SceneFormatError& e) {
    EXPECT_EQ(e.failure().line, 6u);
    EXPECT_NE(e.failure().problem.find("more than 5 lines"), std::string::npos);
  }
}

// Two O records with one index would give two objects one id (the fuzzer
// found it: the scene then failed to load back from its own native JSON).
TEST(Mp3dHouseImport, ARepeatedObjectIndexIsRefusedWithItsLine) {
  graft::testing::TempDir dir;
  const std::string repeated = kHandMadeHouse + std::string(
      "O  0 0 1  1 1 0.4  1 0 0  0 1 0  0.2 0.2 0.2  0 0 0 0 0 0 0 0\n");
  try {
    graft::scene::load_scene_file(write_house(dir, repeated));
    ADD_FAILURE() << "a repeated object index loaded";
  } catch (const SceneFormatError& e) {
    EXPECT_EQ(e.failure().line, 14u);
    EXPECT_NE(e.failure().problem.find("duplicate or negative object index 0"), std::string::npos)
        << e.failure().problem;
  }
}

// Names from text files reach JSON replies, so a line must be valid UTF-8
// (the fuzzer found a category name that made the native JSON unwritable).
TEST(Mp3dHouseImport, ALineThatIsNotUtf8IsRefusedWithItsLine) {
  graft::testing::TempDir dir;
  std::string broken = kHandMadeHouse;
  broken.replace(broken.find("kitchen#table"), 1, "\xff");
  try {
    graft::scene::load_scene_file(write_house(dir, broken));
    ADD_FAILURE() << "invalid UTF-8 loaded";
  } catch (const SceneFormatError& e) {
    EXPECT_EQ(e.failure().line, 11u);
    EXPECT_NE(e.failure().problem.find("not valid UTF-8"), std::string::npos) << e.failure().problem;
  }
}

}  // namespace
