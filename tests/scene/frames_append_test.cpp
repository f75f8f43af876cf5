// New versions of a scene that append frames: read from the native frame
// shape with JSON-pointer errors, validated against the base's last frame,
// and sharing the base's graph and frames (checked by address), while a write
// to a copy detaches and leaves the original as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "scene/scene.h"
#include "scene/scene_documents.h"
#include "wire/wire.h"

namespace {

using graft::json_input::InputError;
using graft::json_input::Reader;
using graft::scene::Frame;
using graft::scene::Scene;
using nlohmann::json;

json frame_json(int index, double timestamp) {
  return {{"index", index},
          {"timestamp", timestamp},
          {"image", "frames/" + std::to_string(index) + ".jpg"},
          {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {0, -3, 1.5}}}},
          {"intrinsics", {{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}}};
}

json frames_json(int first, int count) {
  json frames = json::array();
  for (int i = first; i < first + count; ++i) frames.push_back(frame_json(i, 0.5 * i));
  return frames;
}

// A native scene with two rooms, three objects (bed_1's visible set given) and `frames` frames.
Scene base_scene(int frames) {
  const json doc = {
      {"format", "graft.scene/1"},
      {"scene_id", "flat"},
      {"rooms",
       {{{"id", "kitchen"}, {"box", {{"center", {-2.5, 0, 1.5}}, {"extents", {5, 8, 3}}}}},
        {{"id", "bedroom"}, {"box", {{"center", {2.5, 0, 1.5}}, {"extents", {5, 8, 3}}}}}}},
      {"objects",
       {{{"id", "chair_1"}, {"class", "chair"}, {"room", "kitchen"}, {"normal", {0, 1, 0}},
         {"box", {{"center", {-3, 1, 0.45}}, {"extents", {0.5, 0.5, 0.9}}, {"rotation", {1, 0, 0, 0}}}}},
        {{"id", "chair_2"}, {"class", "chair"}, {"room", "kitchen"}, {"normal", {0, 1, 0}},
         {"box", {{"center", {-2, 1, 0.45}}, {"extents", {0.5, 0.5, 0.9}}, {"rotation", {1, 0, 0, 0}}}}},
        {{"id", "bed_1"}, {"class", "bed"}, {"room", "bedroom"}, {"normal", {0, -1, 0}}, {"visible_frames", {0}},
         {"box", {{"center", {3, 0, 0.3}}, {"extents", {2, 1.6, 0.6}}, {"rotation", {1, 0, 0, 0}}}}}}},
      {"frames", frames_json(0, frames)}};
  auto parsed = graft::scene::parse_scenes(doc, "flat.json");
  EXPECT_TRUE(parsed.failures.empty());
  graft::scene::SceneBuilder scene(parsed.scenes.at(0));
  scene.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>();
  scene.version() = {3, "0123456789abcdef"};
  return std::move(scene).build();
}

std::vector<Frame> parse(const json& frames) { return graft::scene::parse_frames(Reader(frames, "/frames")); }

// The pointer and problem of the InputError `call` throws; fails when it throws none.
std::pair<std::string, std::string> refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    return {e.pointer(), e.problem()};
  }
  ADD_FAILURE() << "accepted";
  return {};
}

TEST(ParseFrames, ReadsTheNativeFrameShape) {
  const auto frames = parse(frames_json(4, 3));
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[0].index, 4);
  EXPECT_DOUBLE_EQ(frames[2].timestamp, 3.0);
  EXPECT_EQ(frames[1].image_path, "frames/5.jpg");
  EXPECT_EQ(frames[1].camera.width, 640);
  EXPECT_NEAR(frames[0].camera.optical_axis().y(), 1.0, 1e-12);
  EXPECT_TRUE(parse(json::array()).empty());
}

TEST(ParseFrames, RefusalsNameTheValueAtFault) {
  json repeated = frames_json(0, 3);
  repeated[2]["index"] = 1;
  EXPECT_EQ(refusal([&] { parse(repeated); }),
            std::make_pair(std::string("/frames/2/index"), std::string("frame indices must increase (got 1 after 1)")));
  json back_in_time = frames_json(0, 3);
  back_in_time[1]["timestamp"] = -1;
  EXPECT_EQ(refusal([&] { parse(back_in_time); }).first, "/frames/1/timestamp");
  json no_intrinsics = frames_json(0, 2);
  no_intrinsics[1].erase("intrinsics");
  EXPECT_EQ(refusal([&] { parse(no_intrinsics); }).first, "/frames/1/intrinsics");
  json skewed = frames_json(0, 1);
  skewed[0]["world_from_cam"]["rotation"][0] = {2, 0, 0};
  EXPECT_EQ(refusal([&] { parse(skewed); }).first, "/frames/0/world_from_cam/rotation");
  EXPECT_EQ(refusal([&] { parse(json::object()); }).first, "/frames");
}

TEST(WithFramesAppended, SharesTheGraphAndTheOldFramesByAddress) {
  const auto base = std::make_shared<const Scene>(base_scene(100));
  const Frame* first_old_frame = &base->frames()[0];
  const Scene next = graft::scene::with_frames_appended(*base, parse(frames_json(100, 5)));

  EXPECT_EQ(next.objects().data(), base->objects().data());
  EXPECT_EQ(next.rooms().data(), base->rooms().data());
  EXPECT_TRUE(next.class_index().shares_storage_with(base->class_index()));
  EXPECT_TRUE(next.object_positions().shares_storage_with(base->object_positions()));
  EXPECT_TRUE(next.visible_frames().shares_storage_with(base->visible_frames()));
  ASSERT_EQ(base->frames().chunk_count(), 1u);
  EXPECT_EQ(&next.frames().chunk(0), &base->frames().chunk(0));
  EXPECT_EQ(&next.frames()[0], first_old_frame);

  ASSERT_EQ(next.frames().size(), 105u);
  EXPECT_EQ(base->frames().size(), 100u);
  EXPECT_EQ(next.frames()[104].index, 104);
  EXPECT_EQ(next.find_frame(102)->image_path, "frames/102.jpg");
  EXPECT_EQ(base->find_frame(102), nullptr);
  EXPECT_EQ(next.version(), graft::scene::SceneVersion{});  // the registry that publishes it sets it
  EXPECT_EQ(base->version().counter, 3u);
  // A given visible set stays as the source gave it.
  EXPECT_EQ(next.visible_frames_of(next.get_object("bed_1")).to_vector(), std::vector<int>{0});
}

TEST(WithFramesAppended, TheNewVersionWritesAsTheWholeSceneWould) {
  const Scene next = graft::scene::with_frames_appended(base_scene(10), parse(frames_json(10, 5)));
  EXPECT_EQ(graft::wire::to_json(next), graft::wire::to_json(base_scene(15)));
}

TEST(WithFramesAppended, RefusesFramesThatDoNotFollowTheScenes) {
  const Scene base = base_scene(10);  // indices 0..9, timestamps 0..4.5
  auto refused = [&](const json& frames) {
    return refusal([&] { graft::scene::with_frames_appended(base, parse(frames)); });
  };
  EXPECT_EQ(refused(frames_json(9, 2)),
            std::make_pair(std::string("/frames/0/index"), std::string("frame indices must increase (got 9 after 9)")));
  EXPECT_EQ(refused(frames_json(3, 1)).first, "/frames/0/index");
  json earlier = frames_json(10, 4);
  earlier[0]["timestamp"] = 4.0;
  EXPECT_EQ(refused(earlier).first, "/frames/0/timestamp");
  json repeated = frames_json(10, 4);
  repeated[3]["index"] = 11;
  EXPECT_EQ(refused(repeated).first, "/frames/3/index");
  EXPECT_EQ(refused(json::array()), std::make_pair(std::string("/frames"), std::string("give at least one frame to append")));
  // Frames built in code are checked the same way, at the pointer the caller names.
  std::vector<Frame> built = parse(frames_json(10, 2));
  built[1].index = 10;
  EXPECT_EQ(refusal([&] { graft::scene::with_frames_appended(base, built, "/body/frames"); }).first,
            "/body/frames/1/index");
  EXPECT_EQ(base.frames().size(), 10u);  // nothing changed
}

TEST(WithFramesAppended, ACopyThatIsWrittenDetachesAndLeavesTheOriginal) {
  const Scene original = base_scene(4);
  graft::scene::SceneBuilder written(original);
  ASSERT_EQ(std::as_const(written).objects().data(), original.objects().data());
  written.objects()[0].label = "stool";
  written.frames()[1].image_path = "elsewhere.jpg";
  written.declared_counts()["chair"] = 9;
  const Scene copy = std::move(written).build();
  EXPECT_NE(copy.objects().data(), original.objects().data());
  EXPECT_EQ(original.objects()[0].label, "chair");
  EXPECT_EQ(original.frames()[1].image_path, "frames/1.jpg");
  EXPECT_EQ(original.count_of("chair"), 2);
  EXPECT_EQ(copy.count_of("chair"), 9);
  EXPECT_EQ(copy.rooms().data(), original.rooms().data());  // the layers not written stay shared
  // A node of the other version is found by its id; a stranger is NotFound.
  EXPECT_EQ(copy.position_of(original.objects()[2]), 2u);
  EXPECT_EQ(copy.visible_frames_of(original.objects()[2]).to_vector(), std::vector<int>{0});
  graft::scene::ObjectNode stranger;
  stranger.id = "piano_1";
  EXPECT_THROW(copy.visible_frames_of(stranger), graft::Error);
}

TEST(WithFramesAppended, StreamingOneFrameAtATimeKeepsFewBlocks) {
  // 30 fps for a minute: each version built from the last, a few old ones still read.
  auto current = std::make_shared<const Scene>(base_scene(1));
  std::vector<std::shared_ptr<const Scene>> in_flight;
  for (int i = 1; i <= 1800; ++i) {
    in_flight.push_back(current);
    if (in_flight.size() > 4) in_flight.erase(in_flight.begin());
    json one = json::array({frame_json(i, i / 30.0)});
    current = std::make_shared<const Scene>(graft::scene::with_frames_appended(*current, parse(one)));
    ASSERT_LE(current->frames().chunk_count(), static_cast<size_t>(std::log2(i + 1.0)) + 1) << i;
    ASSERT_EQ(current->objects().data(), in_flight.front()->objects().data());
  }
  ASSERT_EQ(current->frames().size(), 1801u);
  for (size_t t = 0; t < current->frames().size(); ++t) ASSERT_EQ(current->frames()[t].index, static_cast<int>(t));
  for (const auto& old : in_flight) EXPECT_EQ(old->frames().back().index + 0u, old->frames().size() - 1);
}

}  // namespace
