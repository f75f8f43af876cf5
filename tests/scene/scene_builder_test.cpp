// SceneBuilder: what build() indexes, the invariants it refuses to build
// without, and what a builder started from a published scene shares with it.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "scene/scene.h"

namespace {

using graft::ErrorKind;
using graft::scene::Frame;
using graft::scene::ObjectNode;
using graft::scene::RoomNode;
using graft::scene::Scene;
using graft::scene::SceneBuilder;

ObjectNode object(const std::string& id, const std::string& label, const std::string& room) {
  ObjectNode o;
  o.id = id;
  o.label = label;
  o.room_id = room;
  return o;
}

Frame frame(int index, double timestamp) {
  Frame f;
  f.index = index;
  f.timestamp = timestamp;
  return f;
}

SceneBuilder flat() {
  SceneBuilder s;
  s.id() = "flat";
  s.rooms().push_back(RoomNode{"kitchen", "kitchen", "", {}, {}, std::nullopt});
  s.objects().push_back(object("chair_1", "Chairs", "kitchen"));
  s.objects().push_back(object("chair_2", "chair", "kitchen"));
  s.objects().push_back(object("lamp_1", "lamp", ""));
  s.frames() = std::vector<Frame>{frame(0, 0.0), frame(2, 0.5)};
  s.declared_counts()["Chair"] = 5;
  return s;
}

// The message of the Internal error build() throws, or "" when it builds.
std::string broken(const SceneBuilder& s) {
  try {
    s.build();
  } catch (const graft::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Internal);
    return e.what();
  }
  return "";
}

TEST(SceneBuilder, BuildIndexesClassesIdsAndDeclaredCounts) {
  const Scene scene = flat().build();
  EXPECT_EQ(scene.objects()[0].class_key, "chair");
  ASSERT_EQ(scene.class_index().count("chair"), 1u);
  EXPECT_EQ(scene.class_index().at("chair"), (std::vector<size_t>{0, 1}));
  EXPECT_EQ(scene.find_object("lamp_1"), &scene.objects()[2]);
  EXPECT_EQ(scene.find_room("kitchen"), &scene.rooms()[0]);
  EXPECT_EQ(scene.count_of("chair"), 5);  // declared as "Chair", counted by class key
  EXPECT_EQ(scene.count_of("lamp"), 1);
  ASSERT_NE(scene.vocabulary(), nullptr);  // none given: an empty one
  EXPECT_EQ(scene.instance_label(scene.objects()[1]), "chair#2");
}

TEST(SceneBuilder, RefusesToBuildAGraphThatBreaksAnInvariant) {
  EXPECT_EQ(broken(flat()), "");
  SceneBuilder repeated = flat();
  repeated.objects().push_back(object("chair_1", "stool", "kitchen"));
  EXPECT_EQ(broken(repeated), "scene 'flat' breaks an invariant: an object id is repeated");
  SceneBuilder homeless = flat();
  homeless.objects()[2].room_id = "attic";
  EXPECT_EQ(broken(homeless), "scene 'flat' breaks an invariant: object 'lamp_1' names an unknown room");
  SceneBuilder floating = flat();
  floating.rooms()[0].floor_id = "floor_9";
  EXPECT_EQ(broken(floating), "scene 'flat' breaks an invariant: room 'kitchen' names an unknown floor");
  SceneBuilder backwards = flat();
  backwards.frames().push_back(frame(1, 1.0));
  EXPECT_EQ(broken(backwards), "scene 'flat' breaks an invariant: frame 1 does not follow frame 2");
  SceneBuilder rewound = flat();
  rewound.frames().push_back(frame(3, 0.25));
  EXPECT_EQ(broken(rewound), "scene 'flat' breaks an invariant: frame 3 does not follow frame 2");
  SceneBuilder surplus = flat();
  surplus.visible_frames() = std::vector<graft::scene::VisibleFrames>(4);
  EXPECT_EQ(broken(surplus), "scene 'flat' breaks an invariant: more visible-frame sets than objects");
}

TEST(SceneBuilder, AnLvalueBuilderKeepsItsLayersForMoreWrites) {
  SceneBuilder s = flat();
  const Scene first = s.build();
  s.objects().push_back(object("sofa_1", "sofa", "kitchen"));
  const Scene second = s.build();
  EXPECT_EQ(first.objects().size(), 3u);
  EXPECT_EQ(second.objects().size(), 4u);
  EXPECT_TRUE(second.has_class("sofa"));
  EXPECT_FALSE(first.has_class("sofa"));
}

TEST(SceneBuilder, ANewVersionSharesWhatItDoesNotWrite) {
  SceneBuilder draft = flat();
  draft.version() = {4, "00000000000000aa"};
  const Scene base = std::move(draft).build();
  SceneBuilder next(base);
  EXPECT_EQ(next.version(), graft::scene::SceneVersion{});  // the publisher sets it
  next.append_frames({frame(5, 1.0)});
  const Scene appended = std::move(next).build();
  EXPECT_EQ(appended.objects().data(), base.objects().data());
  EXPECT_TRUE(appended.class_index().shares_storage_with(base.class_index()));
  EXPECT_TRUE(appended.object_positions().shares_storage_with(base.object_positions()));
  EXPECT_TRUE(appended.declared_counts().shares_storage_with(base.declared_counts()));
  EXPECT_EQ(appended.count_of("chair"), 5);  // the given counts are not folded twice
  ASSERT_EQ(appended.frames().size(), 3u);
  EXPECT_EQ(&appended.frames()[0], &base.frames()[0]);
  EXPECT_EQ(base.frames().size(), 2u);

  SceneBuilder relabelled(base);
  relabelled.objects()[2].label = "Chair";
  const Scene written = std::move(relabelled).build();
  EXPECT_NE(written.objects().data(), base.objects().data());
  EXPECT_EQ(written.class_index().at("chair").size(), 3u);
  EXPECT_EQ(base.class_index().at("chair").size(), 2u);  // the base is untouched
}

TEST(SceneBuilder, AppendedFramesMustFollowTheScenes) {
  SceneBuilder next(flat().build());
  try {
    next.append_frames({frame(2, 1.0)}, "/body/frames");
    FAIL() << "appended a frame that does not follow";
  } catch (const graft::json_input::InputError& e) {
    EXPECT_EQ(e.where(), "/body/frames/0/index");
  }
  EXPECT_EQ(next.frames().size(), 2u);  // nothing appended
  EXPECT_THROW(next.append_frames({}), graft::json_input::InputError);
}

TEST(SceneBuilder, AnOverlayOfVisibleFramesLeavesTheGraphShared) {
  const Scene base = flat().build();
  const Scene seen = graft::scene::with_visible_frames(base, std::vector<graft::scene::VisibleFrames>{{0}, {}, {0, 2}});
  EXPECT_EQ(seen.objects().data(), base.objects().data());
  EXPECT_EQ(seen.visible_frames_of(seen.objects()[2]).to_vector(), (std::vector<int>{0, 2}));
  EXPECT_TRUE(base.visible_frames_of(base.objects()[2]).empty());
}

}  // namespace
