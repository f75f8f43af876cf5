// The native loader: a valid scene round-trips, and every validation rule
// rejects its bad input with the file, the JSON path and the problem.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "scene/scene.h"
#include "wire/wire.h"
#include "temp_dir.h"

namespace fs = std::filesystem;
using graft::scene::load_scene_file;
using graft::scene::SceneFormatError;
using graft::scene::SceneStore;
using nlohmann::json;

namespace {

json valid_scene() {
  return json::parse(R"({
    "format": "graft.scene/1",
    "scene_id": "flat",
    "building": {"id": "b0", "box": {"center": [0, 0, 1.5], "extents": [10, 8, 3]}},
    "floors": [{"id": "f0", "building": "b0", "box": {"center": [0, 0, 1.5], "extents": [10, 8, 3]}}],
    "rooms": [
      {"id": "kitchen", "class": "kitchen", "floor": "f0",
       "box": {"center": [-2.5, 0, 1.5], "extents": [5, 8, 3]},
       "polygon": [[-5, -4], [0, -4], [0, 4], [-5, 4]]},
      {"id": "bedroom", "class": "bedroom", "floor": "f0",
       "box": {"center": [2.5, 0, 1.5], "extents": [5, 8, 3], "rotation": [1, 0, 0, 0]}}
    ],
    "objects": [
      {"id": "chair_1", "class": "chair", "room": "kitchen",
       "box": {"center": [-3, 1, 0.45], "extents": [0.5, 0.5, 0.9], "rotation": [1, 0, 0, 0]},
       "normal": [0, 1, 0], "attributes": {"color": "red"}},
      {"id": "chair_2", "class": "Chairs", "room": "kitchen",
       "box": {"center": [-2, 1, 0.45], "extents": [0.5, 0.5, 0.9], "rotation": [0.7071068, 0, 0, 0.7071068]},
       "normal": [1, 0, 0]},
      {"id": "bed_1", "class": "bed", "room": "bedroom", "visible_frames": [0],
       "box": {"center": [3, 0, 0.3], "extents": [2, 1.6, 0.6], "rotation": [1, 0, 0, 0]},
       "normal": [0, -1, 0]}
    ],
    "frames": [
      {"index": 0, "timestamp": 0.0, "image": "frames/0.jpg",
       "world_from_cam": {"rotation": [[1, 0, 0], [0, 0, 1], [0, -1, 0]], "translation": [0, -3, 1.5]},
       "intrinsics": {"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480}},
      {"index": 1, "timestamp": 0.5,
       "world_from_cam": {"rotation": [[1, 0, 0], [0, 0, 1], [0, -1, 0]], "translation": [0, -2.5, 1.5]},
       "intrinsics": {"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480}}
    ]
  })");
}

class LoaderTest : public ::testing::Test {
 protected:
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path path = temp_ / name;
    std::ofstream(path) << text;
    return path;
  }
  fs::path write(const std::string& name, const json& doc) { return write(name, doc.dump()); }

  // Loads `doc` and returns the failure; fails the test when it loads.
  graft::scene::LoadFailure failure_of(const json& doc) {
    const fs::path path = write("bad.json", doc);
    try {
      load_scene_file(path);
    } catch (const SceneFormatError& e) {
      EXPECT_EQ(e.failure().file, path.string());
      return e.failure();
    }
    ADD_FAILURE() << "scene loaded but should not have: " << doc.dump();
    return {};
  }

  const graft::testing::TempDir temp_{"scene-loader"};
};

TEST_F(LoaderTest, LoadsEveryLayerOfAValidScene) {
  const auto scenes = load_scene_file(write("flat.json", valid_scene()));
  ASSERT_EQ(scenes.size(), 1u);
  const auto& s = scenes[0];
  EXPECT_EQ(s.id(), "flat");
  ASSERT_TRUE(s.building().has_value());
  EXPECT_EQ(s.floors().size(), 1u);
  ASSERT_EQ(s.rooms().size(), 2u);
  EXPECT_EQ(s.rooms()[0].polygon.size(), 4u);
  ASSERT_EQ(s.objects().size(), 3u);
  EXPECT_EQ(json::parse(s.objects()[0].attributes)["color"], "red");
  EXPECT_TRUE(s.objects()[2].visible_frames_given);
  EXPECT_FALSE(s.objects()[0].visible_frames_given);
  ASSERT_EQ(s.frames().size(), 2u);
  EXPECT_EQ(s.frames()[0].image_path, "frames/0.jpg");
  EXPECT_DOUBLE_EQ(s.frames()[1].camera.center.y(), -2.5);
  // Optical axis is the rotation's third column: here world +y.
  EXPECT_NEAR(s.frames()[0].camera.optical_axis().y(), 1.0, 1e-12);
}

// The export against the input document, value by value (every leaf, by JSON
// pointer); then what the export adds is exactly the defaults of omitted fields.
TEST_F(LoaderTest, NativeJsonRoundTrips) {
  const json input = valid_scene();
  auto scenes = load_scene_file(write("flat.json", input));
  const json exported = graft::wire::to_json(scenes[0]);
  const json given = input.flatten(), out = exported.flatten();
  for (const auto& [pointer, value] : given.items()) {
    ASSERT_TRUE(out.contains(pointer)) << "the export lost " << pointer;
    if (value.is_number()) {
      // Quaternions come back normalised: 0.7071068 -> 0.70710678...
      EXPECT_NEAR(out[pointer].get<double>(), value.get<double>(), 1e-6) << pointer;
    } else {
      EXPECT_EQ(out[pointer], value) << pointer;
    }
  }
  json added = json::object();
  for (const auto& [pointer, value] : out.items()) {
    if (!given.contains(pointer)) added[pointer] = value;
  }
  const json identity = json::array({1.0, 0.0, 0.0, 0.0});
  json expected_added = json::object();
  expected_added["/building/class"] = "building";
  expected_added["/floors/0/class"] = "floor";
  for (const char* box : {"/building/box", "/floors/0/box", "/rooms/0/box"}) {
    for (int k = 0; k < 4; ++k) expected_added[std::string(box) + "/rotation/" + std::to_string(k)] = identity[k];
  }
  EXPECT_EQ(added, expected_added);

  // And the export loads back to the same export.
  auto reloaded = load_scene_file(write("again.json", exported));
  EXPECT_EQ(graft::wire::to_json(reloaded[0]), exported);
}

TEST_F(LoaderTest, IndexesClassesAndLabelsInstances) {
  auto scenes = load_scene_file(write("flat.json", valid_scene()));
  auto& s = scenes[0];
  s = graft::scene::with_vocabulary(s, std::make_shared<graft::scene::ClassVocabulary>(
      graft::scene::ClassVocabulary::with_default_synonyms()));
  EXPECT_EQ(s.instances_of("CHAIRS").size(), 2u);  // "chair" and "Chairs" fold together
  EXPECT_EQ(s.instance_label(s.objects()[1]), "Chairs#2");
  EXPECT_EQ(s.instance_label(s.objects()[2]), "bed");
  EXPECT_EQ(s.single_instance("bed").id, "bed_1");
  EXPECT_EQ(s.single_instance("chair_2").id, "chair_2");
  try {
    s.single_instance("chair");
    FAIL() << "expected 400";
  } catch (const graft::Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
    EXPECT_EQ(graft::wire::to_json(e.details())["instance_ids"], json({"chair_1", "chair_2"}));
  }
  try {
    s.instances_of("piano");
    FAIL() << "expected 404";
  } catch (const graft::Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::NotFound);
    EXPECT_EQ(graft::wire::to_json(e.details())["classes"], json({"bed", "chair"}));
  }
}

// Every layer is looked up by id from the moment the file is loaded: has_
// says whether, find_ gives the node or null, get_ the node or a 404 naming it.
TEST_F(LoaderTest, LooksUpEveryLayerById) {
  const auto s = load_scene_file(write("flat.json", valid_scene()))[0];
  EXPECT_TRUE(s.has_building("b0"));
  EXPECT_EQ(s.get_building("b0").label, "building");
  EXPECT_TRUE(s.has_floor("f0"));
  EXPECT_EQ(s.find_floor("f0")->building_id, "b0");
  EXPECT_EQ(s.get_room("bedroom").label, "bedroom");
  EXPECT_EQ(s.find_room("kitchen"), &s.rooms()[0]);
  EXPECT_EQ(s.find_object("bed_1"), &s.objects()[2]);
  EXPECT_EQ(s.get_object("chair_2").label, "Chairs");
  // An id of one layer is not a node of another.
  EXPECT_FALSE(s.has_room("chair_1"));
  EXPECT_FALSE(s.has_object("kitchen"));
  EXPECT_FALSE(s.has_building("f0"));
  EXPECT_EQ(s.find_floor("b0"), nullptr);
  EXPECT_EQ(s.find_building("nowhere"), nullptr);
  for (const auto& lookup : std::vector<std::function<void()>>{
           [&] { s.get_building("f0"); }, [&] { s.get_floor("kitchen"); }, [&] { s.get_room("attic"); },
           [&] { s.get_object("kitchen"); }}) {
    try {
      lookup();
      FAIL() << "expected 404";
    } catch (const graft::Error& e) {
      EXPECT_EQ(e.kind(), graft::ErrorKind::NotFound);
      EXPECT_NE(std::string(e.what()).find("is not in scene 'flat'"), std::string::npos) << e.what();
    }
  }
}

TEST_F(LoaderTest, NormalisesSmallQuaternionDrift) {
  json doc = valid_scene();
  doc["objects"][0]["box"]["rotation"] = {1.0004, 0, 0, 0};
  const auto scenes = load_scene_file(write("drift.json", doc));
  EXPECT_NEAR(scenes[0].objects()[0].box.world_from_box.norm(), 1.0, 1e-12);
}

struct BadCase {
  const char* name;
  std::function<void(json&)> corrupt;
  const char* json_path;
  const char* problem_part;
};

TEST_F(LoaderTest, EveryValidationRuleNamesPathAndProblem) {
  const std::vector<BadCase> cases = {
      {"missing objects", [](json& d) { d.erase("objects"); }, "/objects", "is required"},
      {"missing scene id", [](json& d) { d.erase("scene_id"); }, "/scene_id", "is required"},
      {"wrong format", [](json& d) { d["format"] = "graft.scene/9"; }, "/format", "unsupported format"},
      {"mistyped class", [](json& d) { d["objects"][0]["class"] = 7; }, "/objects/0/class",
       "must be a non-empty string, got integer"},
      {"mistyped center", [](json& d) { d["objects"][1]["box"]["center"] = "here"; },
       "/objects/1/box/center", "must be an array, got string"},
      {"short center", [](json& d) { d["objects"][1]["box"]["center"] = {1, 2}; },
       "/objects/1/box/center", "must be 3 numbers, got 2"},
      {"string in vector", [](json& d) { d["objects"][1]["box"]["center"][2] = "x"; },
       "/objects/1/box/center/2", "must be a number, got string"},
      // nlohmann writes infinity as null, and null is an absent number.
      {"infinite", [](json& d) { d["objects"][0]["box"]["center"][0] = 1e308 * 10; },
       "/objects/0/box/center/0", "must be a number, got null"},
      {"zero quaternion", [](json& d) { d["objects"][0]["box"]["rotation"] = {0, 0, 0, 0}; },
       "/objects/0/box/rotation", "quaternion is zero"},
      {"far from unit", [](json& d) { d["objects"][0]["box"]["rotation"] = {2, 0, 0, 0}; },
       "/objects/0/box/rotation", "not unit"},
      {"missing rotation", [](json& d) { d["objects"][0]["box"].erase("rotation"); },
       "/objects/0/box/rotation", "is required"},
      {"zero extent", [](json& d) { d["objects"][2]["box"]["extents"][1] = 0; },
       "/objects/2/box/extents/1", "positive"},
      {"negative extent", [](json& d) { d["objects"][2]["box"]["extents"][0] = -1; },
       "/objects/2/box/extents/0", "positive"},
      {"zero normal", [](json& d) { d["objects"][2]["normal"] = {0, 0, 0}; }, "/objects/2/normal",
       "zero"},
      {"duplicate object id", [](json& d) { d["objects"][1]["id"] = "chair_1"; }, "/objects/1/id",
       "duplicate id"},
      {"id shared across layers", [](json& d) { d["objects"][1]["id"] = "kitchen"; },
       "/objects/1/id", "duplicate id"},
      {"dangling room", [](json& d) { d["objects"][0]["room"] = "attic"; }, "/objects/0/room",
       "unknown room 'attic'"},
      {"dangling floor", [](json& d) { d["rooms"][1]["floor"] = "f9"; }, "/rooms/1/floor",
       "unknown floor 'f9'"},
      {"dangling building", [](json& d) { d["floors"][0]["building"] = "b9"; },
       "/floors/0/building", "unknown building"},
      {"parent from another layer", [](json& d) { d["objects"][0]["room"] = "f0"; }, "/objects/0/room",
       "unknown room 'f0'"},
      {"bad polygon", [](json& d) { d["rooms"][0]["polygon"] = {{0, 0}, {1, 1}}; },
       "/rooms/0/polygon", "at least 3"},
      {"non-orthonormal frame",
       [](json& d) { d["frames"][0]["world_from_cam"]["rotation"][0] = {2, 0, 0}; },
       "/frames/0/world_from_cam/rotation", "not orthonormal"},
      {"reflection frame",
       [](json& d) { d["frames"][0]["world_from_cam"]["rotation"][0] = {-1, 0, 0}; },
       "/frames/0/world_from_cam/rotation", "det +1"},
      {"zero focal", [](json& d) { d["frames"][1]["intrinsics"]["fx"] = 0; },
       "/frames/1/intrinsics/fx", "positive"},
      {"negative height", [](json& d) { d["frames"][1]["intrinsics"]["height"] = -480; },
       "/frames/1/intrinsics/height", "must be an integer in [1, 2147483647], got -480"},
      {"frame index beyond int", [](json& d) { d["frames"][1]["index"] = 4294967297ULL; },
       "/frames/1/index", "must be an integer in [0, 2147483647], got 4294967297"},
      {"negative frame index", [](json& d) { d["frames"][0]["index"] = -1; }, "/frames/0/index",
       "must be an integer in [0, 2147483647], got -1"},
      {"visible frame beyond int", [](json& d) { d["objects"][2]["visible_frames"] = {4294967296LL}; },
       "/objects/2/visible_frames/0", "got 4294967296"},
      {"count beyond int", [](json& d) { d["object_counts"] = {{"chair", 4294967298LL}}; },
       "/object_counts/chair", "got 4294967298"},
      {"fractional width", [](json& d) { d["frames"][1]["intrinsics"]["width"] = 640.5; },
       "/frames/1/intrinsics/width", "must be an integer"},
      {"attributes not an object", [](json& d) { d["objects"][0]["attributes"] = {1, 2}; },
       "/objects/0/attributes", "must be an object, got array"},
      {"frames out of order", [](json& d) { d["frames"][1]["index"] = 0; }, "/frames/1/index",
       "must increase"},
      {"unknown visible frame", [](json& d) { d["objects"][2]["visible_frames"] = {0, 7}; },
       "/objects/2/visible_frames/1", "unknown frame index 7"},
      {"object not an object", [](json& d) { d["objects"][0] = 3; }, "/objects/0",
       "must be an object, got integer"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    json doc = valid_scene();
    c.corrupt(doc);
    const auto failure = failure_of(doc);
    EXPECT_EQ(failure.json_path, c.json_path);
    EXPECT_NE(failure.problem.find(c.problem_part), std::string::npos) << failure.problem;
    EXPECT_NE(failure.message().find(failure.json_path), std::string::npos);
  }
}

// Refusals of the reader itself (before any value is built): the file and the
// pointer of the offending value.
TEST_F(LoaderTest, ReaderRefusalsNameFileAndPointer) {
  std::string text = valid_scene().dump();
  struct RawCase {
    const char* name;
    std::string text;
    const char* json_path;
    const char* problem_part;
  };
  auto replaced = [&text](const std::string& from, const std::string& to) {
    std::string out = text;
    out.replace(out.find(from), from.size(), to);
    return out;
  };
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  // Levels 1-4 are the root, objects, objects/0 and attributes: the 61st array is the 65th level.
  std::string deep_pointer = "/objects/0/attributes/deep";
  for (int i = 0; i < 60; ++i) deep_pointer += "/0";
  const std::vector<RawCase> cases = {
      {"overflowing extent", replaced("\"extents\":[0.5,0.5,0.9]", "\"extents\":[1e309,0.5,0.9]"),
       "/objects/0/box/extents/0", "not finite"},
      {"attributes nested 100000 deep", replaced("{\"color\":\"red\"}", "{\"deep\":" + deep + "}"),
       deep_pointer.c_str(), "nested deeper than 64 levels"},
      {"NaN literal", replaced("\"timestamp\":0.5", "\"timestamp\":NaN"), "/frames/1/timestamp",
       "invalid JSON"},
      {"syntax error", "{\"format\": ", "/format", "invalid JSON"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path path = write("raw.json", c.text);
    try {
      load_scene_file(path);
      ADD_FAILURE() << "loaded";
    } catch (const SceneFormatError& e) {
      EXPECT_EQ(e.failure().file, path.string());
      EXPECT_EQ(e.failure().json_path, c.json_path);
      EXPECT_NE(e.failure().problem.find(c.problem_part), std::string::npos) << e.failure().problem;
    }
  }
}

// The store's limits are the caller's (the server's limits.scene_json).
TEST_F(LoaderTest, StoreAppliesItsJsonLimits) {
  write("flat.json", valid_scene());
  graft::scene::StoreOptions options;
  options.json_limits.max_array_items = 3;
  const auto store = SceneStore::load({temp_.path()}, options);
  EXPECT_TRUE(store->scenes().empty());
  ASSERT_EQ(store->failures().size(), 1u);
  EXPECT_EQ(store->failures()[0].json_path, "/objects/0/box/rotation");  // keys are written sorted
  EXPECT_EQ(store->failures()[0].problem, "array has more than 3 items");
}

TEST_F(LoaderTest, RejectsBrokenFilesWithTheirName) {
  const fs::path syntax = write("syntax.json", std::string("{\"format\": "));
  const fs::path unknown = write("unknown.json", std::string("[1, 2]"));
  for (const auto& path : {syntax, unknown, temp_.path() / "absent.json"}) {
    try {
      load_scene_file(path);
      FAIL() << path;
    } catch (const SceneFormatError& e) {
      EXPECT_EQ(e.failure().file, path.string());
      EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
    }
  }
}

TEST_F(LoaderTest, StoreLoadsGoodScenesAndListsBadOnes) {
  fs::create_directories(temp_.path() / "scenes" / "nested");
  write("scenes/flat.json", valid_scene());
  json other = valid_scene();
  other["scene_id"] = "flat_copy";
  write("scenes/nested/copy.json", other);
  json broken = valid_scene();
  broken["objects"][0]["box"]["extents"][0] = 0;
  write("scenes/broken.json", broken);
  write("scenes/duplicate.json", valid_scene());
  write("scenes/notes.txt", std::string("not a scene"));

  const auto store =
      SceneStore::load({temp_.path() / "scenes", temp_.path() / "missing_folder"}, graft::scene::StoreOptions{});
  EXPECT_EQ(store->scenes().size(), 2u);
  ASSERT_NE(store->find("flat"), nullptr);
  ASSERT_NE(store->find("flat_copy"), nullptr);
  EXPECT_EQ(store->find("nope"), nullptr);
  EXPECT_THROW(store->get("nope"), graft::Error);
  ASSERT_EQ(store->failures().size(), 3u);
  std::string all;
  for (const auto& f : store->failures()) all += f.message() + "\n";
  EXPECT_NE(all.find("broken.json at /objects/0/box/extents/0"), std::string::npos) << all;
  EXPECT_NE(all.find("duplicate scene id 'flat'"), std::string::npos) << all;
  EXPECT_NE(all.find("missing_folder: no such file or folder"), std::string::npos) << all;
  // The loaded scene is indexed and ready for class lookups.
  EXPECT_EQ(store->get("flat")->instances_of("chair").size(), 2u);
}

// A failure of any kind (not only SceneFormatError) in one file never stops the others.
TEST_F(LoaderTest, CompletionHookRunsAndItsFailureIsListed) {
  write("flat.json", valid_scene());
  json other = valid_scene();
  other["scene_id"] = "second";
  write("second.json", other);
  other["scene_id"] = "third";
  write("third.json", other);
  graft::scene::StoreOptions options;
  options.complete_scene = [](const graft::scene::Scene& scene) {
    if (scene.id() == "second") throw std::runtime_error("cannot complete");
    if (scene.id() == "third") throw std::bad_alloc();
    graft::SharedVector<graft::scene::VisibleFrames> sets = scene.visible_frames();
    sets[0] = {1};
    return sets;
  };
  const auto store = SceneStore::load({temp_.path()}, options);
  ASSERT_EQ(store->scenes().size(), 1u);
  const auto flat = store->get("flat");
  EXPECT_EQ(flat->visible_frames_of(flat->objects()[0]).to_vector(), std::vector<int>({1}));
  ASSERT_EQ(store->failures().size(), 2u);
  EXPECT_EQ(store->failures()[0].problem, "cannot complete");
  EXPECT_NE(store->failures()[1].file.find("third.json"), std::string::npos);
}

}  // namespace

namespace {

TEST(SceneFiles, ResolveInsideRefusesPathsOutsideTheSceneFolder) {
  const graft::testing::TempDir temp("scene-inside");
  const fs::path& root = temp.path();
  fs::create_directories(root / "scene" / "frames");
  std::ofstream(root / "scene" / "frames" / "0.jpg") << "x";
  std::ofstream(root / "secret.txt") << "y";
  fs::create_symlink(root / "secret.txt", root / "scene" / "frames" / "link.jpg");
  graft::scene::SceneBuilder draft;
  draft.base_dir() = root / "scene";
  const graft::scene::Scene scene = std::move(draft).build();
  EXPECT_TRUE(scene.resolve_inside("frames/0.jpg").has_value());
  EXPECT_TRUE(scene.resolve_inside("./frames/../frames/0.jpg").has_value());
  EXPECT_FALSE(scene.resolve_inside("../secret.txt").has_value());
  EXPECT_FALSE(scene.resolve_inside("frames/link.jpg").has_value());  // symlink out
  EXPECT_FALSE(scene.resolve_inside((root / "secret.txt").string()).has_value());  // absolute
  EXPECT_FALSE(scene.resolve_inside("frames/missing.jpg").has_value());
  EXPECT_FALSE(scene.resolve_inside("frames").has_value());  // a folder is not a file
  EXPECT_FALSE(scene.resolve_inside("").has_value());
}

}  // namespace
