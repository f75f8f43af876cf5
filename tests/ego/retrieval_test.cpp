// Algorithm A3 on hand-built scenes whose scores are known: ranking by
// (c_t, s_t), the de-duplication window, top-k, fallback, given visible-frame
// sets, and every bad input.
#include <gtest/gtest.h>

#include <optional>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "ego/ego.h"
#include "temp_dir.h"
#include "wire/wire.h"

namespace {

using graft::ego::Params;
using graft::geometry::Vec3;
using graft::scene::Frame;
using graft::scene::ObjectNode;
using graft::scene::Scene;
using graft::scene::SceneBuilder;

// A 320x240 camera at `eye` looking at `target` (world z up).
Frame frame_looking(int index, const Vec3& eye, const Vec3& target) {
  Frame f;
  f.index = index;
  f.timestamp = 0.5 * index;
  const Vec3 z = (target - eye).normalized();
  const Vec3 x = z.cross(Vec3::UnitZ()).normalized();
  f.camera.world_from_cam_rotation.col(0) = x;
  f.camera.world_from_cam_rotation.col(1) = z.cross(x);
  f.camera.world_from_cam_rotation.col(2) = z;
  f.camera.center = eye;
  f.camera.fx = f.camera.fy = 265;
  f.camera.cx = 160;
  f.camera.cy = 120;
  f.camera.width = 320;
  f.camera.height = 240;
  f.image_path = "frames/" + std::to_string(index) + ".png";
  return f;
}

ObjectNode object(const std::string& id, const std::string& label, const Vec3& center) {
  ObjectNode o;
  o.id = id;
  o.label = label;
  o.box.center = center;
  o.box.extents = Vec3::Constant(0.3);
  return o;
}

Scene index_scene(SceneBuilder& s) {
  s.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>(
      graft::scene::ClassVocabulary::with_default_synonyms());
  return s.build();
}

// A mug at (0, 0, 1) seen head-on from distance d(t): score = 1 / max(d, 1)
// while d <= 4. Frame indices are 100 + 2t so indices and positions differ.
Scene walk_scene() {
  std::map<int, double> special = {{10, 1.0}, {12, 1.01}, {30, 1.5}, {40, 1.2}, {50, 2.0},
                                   {57, 5.0}, {58, 5.0},  {59, 5.0}};
  SceneBuilder s;
  s.id() = "walk";
  s.objects().push_back(object("mug_1", "mug", {0, 0, 1}));
  s.objects().push_back(object("ghost_1", "ghost", {0, 0, 30}));  // never within 4 m
  for (int t = 0; t < 60; ++t) {
    const double d = special.count(t) ? special[t] : 3.5;
    s.frames().push_back(frame_looking(100 + 2 * t, {0, -d, 1}, {0, 0, 1}));
  }
  return index_scene(s);
}

std::vector<size_t> positions(const graft::ego::Ranking& r) {
  std::vector<size_t> out;
  for (const auto& f : r.frames) out.push_back(f.position);
  return out;
}

graft::ego::Ranking rank(const Scene& s, const std::string& cls, int k, int window) {
  Params p;
  p.k = k;
  p.dedup_window = window;
  return graft::ego::rank_frames(s, graft::ego::resolve_targets(s, {cls}, {}), p);
}

TEST(EgoRanking, ScoresFollowDistance) {
  const Scene s = walk_scene();
  const auto r = rank(s, "mug", 1, 15);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].position, 10u);
  EXPECT_EQ(r.frames[0].visible_targets, 1);
  EXPECT_NEAR(r.frames[0].score, 1.0, 1e-9);
  EXPECT_NEAR(r.frames[0].targets[0].distance, 1.0, 1e-12);
  EXPECT_EQ(r.candidate_frames, 57u);  // the last three frames are 5 m away
  EXPECT_FALSE(r.fallback);
}

// A request's frame scores are counted before any is computed: 60 frames x
// 2 targets is 120, refused under a budget of 119 and ranked at 120.
TEST(EgoRanking, TheFrameScoreBudgetIsCheckedBeforeScoring) {
  const Scene s = walk_scene();
  Params p;
  p.k = 1;
  const auto both = graft::ego::resolve_targets(s, {"mug", "ghost"}, {});
  try {
    graft::ego::rank_frames(s, both, p, 119);
    FAIL() << "ranked over the budget";
  } catch (const graft::Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
    EXPECT_NE(e.message().find("scoring 60 frames for 2 objects is over the 119 frame scores"), std::string::npos)
        << e.message();
    EXPECT_NE(e.message().find("answer.max_frame_scores"), std::string::npos);
  }
  EXPECT_EQ(graft::ego::rank_frames(s, both, p, 120).frames.size(), 1u);
  EXPECT_THROW(graft::ego::appearance_order(s, {"mug", "ghost"}, p, 119), graft::Error);
  EXPECT_EQ(graft::ego::appearance_order(s, {"mug", "ghost"}, p, 120).classes.size(), 2u);
  EXPECT_EQ(graft::ego::rank_frames(s, both, p).frames.size(), 1u) << "0: no budget";
}

TEST(EgoRanking, DeduplicationWindowSkipsNeighboursOfChosenFrames) {
  const Scene s = walk_scene();
  // Window 15: 12 and 30 and 50 fall near 10 or 40; then every remaining frame
  // ties at 1/3.5 and the earliest free one is 56 (0-25 and 25-55 are blocked).
  EXPECT_EQ(positions(rank(s, "mug", 4, 15)), (std::vector<size_t>{10, 40, 56}));
  EXPECT_EQ(positions(rank(s, "mug", 2, 15)), (std::vector<size_t>{10, 40}));
  // Without a window the raw score order shows.
  EXPECT_EQ(positions(rank(s, "mug", 4, 0)), (std::vector<size_t>{10, 12, 40, 30}));
  // |12 - 10| = 2: outside a window of 1, inside a window of 2 (the bound is inclusive).
  EXPECT_EQ(positions(rank(s, "mug", 2, 1)), (std::vector<size_t>{10, 12}));
  EXPECT_EQ(positions(rank(s, "mug", 4, 2)), (std::vector<size_t>{10, 40, 30, 50}));
}

TEST(EgoRanking, EqualScoresKeepChronologicalOrder) {
  const Scene s = walk_scene();
  const auto r = rank(s, "mug", 8, 0);
  // After the five special frames come the 3.5 m frames, earliest first.
  EXPECT_EQ(positions(r), (std::vector<size_t>{10, 12, 40, 30, 50, 0, 1, 2}));
}

TEST(EgoRanking, FallbackSpreadsKFramesWhenNothingIsVisible) {
  const Scene s = walk_scene();
  const auto r = rank(s, "ghost", 3, 15);
  EXPECT_TRUE(r.fallback);
  EXPECT_EQ(r.candidate_frames, 0u);
  EXPECT_EQ(positions(r), (std::vector<size_t>{10, 30, 50}));
  for (const auto& f : r.frames) {
    EXPECT_EQ(f.visible_targets, 0);
    EXPECT_EQ(f.score, 0.0);
    EXPECT_FALSE(f.targets[0].depth_pass);
  }
  const auto json = graft::wire::to_json(s, r);
  EXPECT_TRUE(json["fallback"].get<bool>());
  EXPECT_EQ(json["frames"][0]["index"], 120);
}

TEST(EgoRanking, MoreVisibleTargetsBeatAHigherScore) {
  SceneBuilder draft;
  draft.id() = "pair";
  draft.objects().push_back(object("a", "cup", {0, 0, 1}));
  draft.objects().push_back(object("b", "cup", {1.5, 0, 1}));
  draft.frames().push_back(frame_looking(0, {0, -1, 1}, {0, 0, 1}));        // a close and centred, b outside
  draft.frames().push_back(frame_looking(1, {0.75, -3, 1}, {0.75, 0, 1}));  // both, farther
  const Scene s = index_scene(draft);
  const auto r = rank(s, "cup", 2, 0);
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.frames[0].position, 1u);
  EXPECT_EQ(r.frames[0].visible_targets, 2);
  EXPECT_NEAR(r.frames[0].score, r.frames[0].targets[0].score + r.frames[0].targets[1].score, 1e-15);
  EXPECT_EQ(r.frames[1].position, 0u);
  EXPECT_EQ(r.frames[1].visible_targets, 1);
  EXPECT_GT(r.frames[1].score, r.frames[0].score);  // c_t decides before s_t
  EXPECT_FALSE(r.frames[1].targets[1].visible);
  // Every score component is in the JSON, with the visible targets named.
  const auto json = graft::wire::to_json(s, r);
  const auto& first = json["frames"][0];
  EXPECT_EQ(first["visible_targets"], nlohmann::json::array({"a", "b"}));
  for (const char* key : {"n", "d", "cos_angle", "prox", "ctr", "cov", "score", "pixel", "gate"})
    EXPECT_TRUE(first["targets"][0].contains(key)) << key;
  EXPECT_EQ(json["frames"][1]["visible_targets"], nlohmann::json::array({"a"}));
  EXPECT_EQ(json["targets"][1]["label"], "cup#2");
}

TEST(EgoRanking, ObjectIdsSelectSingleInstances) {
  Scene s = walk_scene();
  Params p;
  const auto targets = graft::ego::resolve_targets(s, {}, {"mug_1"});
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_EQ(graft::ego::rank_frames(s, targets, p).frames[0].position, 10u);
}

TEST(EgoRanking, AGivenVisibleFrameSetGatesOtherFramesOut) {
  SceneBuilder given(walk_scene());
  given.visible_frames() = {{100 + 2 * 40, 100 + 2 * 50}, {}};
  given.objects()[0].visible_frames_given = true;
  const Scene s = given.build();
  const auto r = rank(s, "mug", 4, 0);
  EXPECT_EQ(positions(r), (std::vector<size_t>{40, 50}));
  EXPECT_EQ(r.candidate_frames, 2u);
  const auto view = graft::ego::score_object(s, s.objects()[0], s.frames()[10], Params());
  EXPECT_FALSE(view.listed);
  EXPECT_FALSE(view.visible);
  EXPECT_TRUE(view.corners_pass && view.depth_pass && view.angle_pass);
}

TEST(EgoVisibleFrames, ComputedForObjectsWithoutAGivenSet) {
  SceneBuilder given(walk_scene());
  given.visible_frames() = {{}, {100}};
  given.objects()[1].visible_frames_given = true;
  Scene s = given.build();
  s = graft::scene::with_visible_frames(s, graft::ego::compute_visible_frames(s, Params()));
  std::vector<int> expected;
  for (int t = 0; t <= 56; ++t) expected.push_back(100 + 2 * t);
  EXPECT_EQ(s.visible_frames_of(s.objects()[0]).to_vector(), expected);
  EXPECT_FALSE(s.objects()[0].visible_frames_given);
  EXPECT_EQ(s.visible_frames_of(s.objects()[1]).to_vector(), std::vector<int>{100});  // given sets are kept
}

// Appending frames extends V_i by scoring the new frames alone, and the sets
// equal a full recomputation; the objects are not copied for it.
TEST(EgoVisibleFrames, ExtendingAfterAnAppendEqualsComputingFromScratch) {
  const Scene whole = [] {
    SceneBuilder given(walk_scene());
    given.visible_frames() = {{}, {100, 150}};
    given.objects()[1].visible_frames_given = true;
    const Scene s = given.build();
    return graft::scene::with_visible_frames(s, graft::ego::compute_visible_frames(s, Params()));
  }();
  SceneBuilder first_seven(whole);
  first_seven.frames() = std::vector<Frame>(whole.frames().begin(), whole.frames().begin() + 7);
  Scene grown = first_seven.build();
  grown = graft::scene::with_visible_frames(grown, graft::ego::compute_visible_frames(grown, Params()));
  for (size_t end : {8, 20, 33, 59, 60}) {
    const size_t first = grown.frames().size();
    const Scene before = grown;
    grown = graft::scene::with_frames_appended(
        grown, std::vector<Frame>(whole.frames().begin() + static_cast<std::ptrdiff_t>(first),
                                  whole.frames().begin() + static_cast<std::ptrdiff_t>(end)));
    grown = graft::scene::with_visible_frames(grown, graft::ego::extend_visible_frames(grown, first, Params()));
    EXPECT_EQ(grown.objects().data(), before.objects().data()) << end;  // the graph stays shared
    // The mug's computed set is the full computation's up to the last frame so far.
    const auto expected = whole.visible_frames_of(whole.objects()[0]).to_vector();
    const auto prefix_end = std::upper_bound(expected.begin(), expected.end(), grown.frames().back().index);
    EXPECT_EQ(grown.visible_frames_of(grown.objects()[0]).to_vector(), std::vector<int>(expected.begin(), prefix_end))
        << "after " << end;
    EXPECT_EQ(grown.visible_frames_of(grown.objects()[1]).to_vector(), (std::vector<int>{100, 150}));  // given: kept
  }
  EXPECT_EQ(grown.visible_frames_of(grown.objects()[0]).size(), 57u);
}

std::optional<graft::ErrorKind> kind_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const graft::Error& e) {
    return e.kind();
  } catch (const graft::json_input::InputError&) {
    return graft::ErrorKind::BadArgument;  // a parameter refused with its pointer, as the server reads it
  }
  return std::nullopt;
}

TEST(EgoErrors, BadInputGetsTheRightStatus) {
  const Scene s = walk_scene();
  SceneBuilder emptied(s);
  emptied.frames().clear();
  emptied.visible_frames().clear();
  const Scene empty = emptied.build();
  Params p;
  const auto mug = graft::ego::resolve_targets(s, {"mug"}, {});
  EXPECT_EQ(kind_of([&] { graft::ego::resolve_targets(s, {"piano"}, {}); }), graft::ErrorKind::NotFound);
  EXPECT_EQ(kind_of([&] { graft::ego::resolve_targets(s, {}, {"mug_9"}); }), graft::ErrorKind::NotFound);
  EXPECT_EQ(kind_of([&] { graft::ego::resolve_targets(s, {}, {}); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::resolve_targets(s, {"mug"}, {"mug_1"}); }), graft::ErrorKind::BadArgument);
  p.k = 61;
  EXPECT_EQ(kind_of([&] { graft::ego::rank_frames(s, mug, p); }), graft::ErrorKind::BadArgument);  // more than the 60 frames
  p.k = 0;
  EXPECT_EQ(kind_of([&] { graft::ego::rank_frames(s, mug, p); }), graft::ErrorKind::BadArgument);
  p.k = 2;
  EXPECT_EQ(kind_of([&] { graft::ego::rank_frames(empty, mug, p); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::rank_frames(s, {}, p); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::appearance_order(s, {}, p); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::appearance_order(s, {"piano"}, p); }), graft::ErrorKind::NotFound);
  EXPECT_EQ(kind_of([&] { graft::ego::appearance_order(s, {"mug", "Mugs"}, p); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::appearance_order(empty, {"mug"}, p); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::wire::frames_page(empty, 0, 10); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::wire::frames_page(s, -1, 10); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::wire::frames_page(s, 0, 0); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { graft::ego::frame_image_file(s, 101); }), graft::ErrorKind::NotFound);  // no such index
  try {
    graft::ego::rank_frames(empty, mug, p);
    FAIL() << "a scene without frames must be refused";
  } catch (const graft::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no posed frames"), std::string::npos);
  }
}

// One reader serves the image route and the model's frames: the same bytes and
// content type, by extension in any case; other types and missing files refused.
TEST(EgoFrameImages, OneReaderDecidesBytesAndContentType) {
  const graft::testing::TempDir dir("frame-images");
  SceneBuilder s(walk_scene());
  s.base_dir() = dir.path();
  const std::vector<std::pair<std::string, std::string>> files = {
      {"a.png", "image/png"}, {"b.JPG", "image/jpeg"}, {"c.jpeg", "image/jpeg"}, {"d.WebP", "image/webp"}};
  for (size_t i = 0; i < files.size(); ++i) {
    std::ofstream(dir / files[i].first, std::ios::binary) << "bytes of " << files[i].first << '\0' << "tail";
    s.frames()[i].image_path = files[i].first;
    const graft::ego::FrameImage image = graft::ego::read_frame_image(s.build(), s.frames()[i].index);
    EXPECT_EQ(image.content_type, files[i].second) << files[i].first;
    EXPECT_EQ(image.bytes, "bytes of " + files[i].first + std::string(1, '\0') + "tail");
  }
  std::ofstream(dir / "e.bmp") << "BM";
  s.frames()[4].image_path = "e.bmp";
  s.frames()[5].image_path = "missing.png";
  s.frames()[6].image_path = "../outside.png";
  for (int i : {4, 5, 6}) {
    EXPECT_EQ(kind_of([&] { graft::ego::read_frame_image(s.build(), s.frames()[i].index); }), graft::ErrorKind::NotFound) << s.frames()[i].image_path;
  }
}

TEST(EgoFramesPage, PagesInChronologicalOrder) {
  const Scene s = walk_scene();
  const auto page = graft::wire::frames_page(s, 58, 10);
  EXPECT_EQ(page["total"], 60);
  ASSERT_EQ(page["frames"].size(), 2u);
  EXPECT_EQ(page["frames"][0]["index"], 216);
  EXPECT_EQ(page["frames"][0]["position"], 58);
  EXPECT_EQ(page["frames"][1]["intrinsics"]["fx"], 265.0);
  EXPECT_TRUE(page["frames"][1].contains("world_from_cam"));
  EXPECT_EQ(graft::wire::frames_page(s, 60, 10)["frames"].size(), 0u);  // past the end: an empty page
}

TEST(EgoAppearanceOrder, OrdersByFirstVisibleFrameAndReportsTiesAndUnseen) {
  // Frames 0-9 look at the mug from 3 m; frames 10-19 turn to a vase and a bowl
  // standing side by side; the ghost is never within 4 m.
  SceneBuilder draft;
  draft.id() = "order";
  draft.objects().push_back(object("mug_1", "mug", {0, 3, 1}));
  draft.objects().push_back(object("vase_1", "vase", {2.8, -0.2, 1}));
  draft.objects().push_back(object("bowl_1", "bowl", {2.8, 0.2, 1}));
  draft.objects().push_back(object("ghost_1", "ghost", {0, 0, 30}));
  for (int t = 0; t < 20; ++t) draft.frames().push_back(frame_looking(t, {0, 0, 1}, t < 10 ? Vec3(0, 3, 1) : Vec3(3, 0, 1)));
  const Scene s = index_scene(draft);
  const auto order = graft::ego::appearance_order(s, {"vase", "ghost", "bowl", "mug"}, Params());
  ASSERT_EQ(order.classes.size(), 4u);
  EXPECT_EQ(order.classes[0].query, "mug");
  EXPECT_EQ(order.classes[0].rank, 1);
  EXPECT_EQ(*order.classes[0].first_position, 0u);
  EXPECT_FALSE(order.classes[0].tied);
  EXPECT_EQ(order.classes[1].query, "vase");  // ties keep the asked order
  EXPECT_EQ(order.classes[2].query, "bowl");
  EXPECT_EQ(*order.classes[1].first_position, 10u);
  EXPECT_EQ(order.classes[1].rank, 2);
  EXPECT_EQ(order.classes[2].rank, 2);
  EXPECT_TRUE(order.classes[1].tied && order.classes[2].tied);
  EXPECT_TRUE(order.has_ties);
  EXPECT_EQ(order.classes[3].query, "ghost");
  EXPECT_EQ(order.classes[3].rank, 0);
  EXPECT_EQ(order.never_seen, std::vector<std::string>{"ghost"});
  const auto json = graft::wire::to_json(s, order);
  EXPECT_EQ(json["order"], nlohmann::json::array({"mug", "vase", "bowl"}));
  EXPECT_EQ(json["classes"][3]["seen"], false);
  // A threshold above a frame's score moves the first sighting later or removes it.
  Params strict;
  strict.visibility_threshold = 0.5;
  EXPECT_EQ(graft::ego::appearance_order(s, {"mug"}, strict).never_seen, std::vector<std::string>{"mug"});
}

}  // namespace

namespace {

// The ranking scores all frames in one batched pass (shared per-frame work,
// four corners per instruction); its c_t and s_t must be exactly what scoring
// each frame on its own gives, on a walk that circles furniture so that boxes
// are often partly in view.
TEST(EgoRanking, BatchedCountsEqualScoringEachFrameOnItsOwn) {
  SceneBuilder draft;
  draft.id() = "circle";
  draft.objects().push_back(object("sofa_1", "sofa", {1.0, 0.5, 0.4}));
  draft.objects().push_back(object("tv_1", "tv", {-1.5, 1.0, 1.0}));
  draft.objects().push_back(object("bed_1", "bed", {0.5, -1.5, 0.3}));
  draft.objects()[2].box.extents = Vec3(2.0, 1.6, 0.6);
  draft.objects()[2].box.world_from_box = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Vec3::UnitZ()));
  const int n = 720;
  for (int t = 0; t < n; ++t) {
    const double a = 2 * M_PI * t / n;
    const Vec3 eye(2.5 * std::cos(a), 2.0 * std::sin(a), 1.45);
    const Vec3 look(0.8 * std::cos(5 * a), 0.8 * std::sin(3 * a), 0.7);
    draft.frames().push_back(frame_looking(t, eye, look));
  }
  const Scene s = index_scene(draft);
  Params p;
  p.k = n;
  p.dedup_window = 0;
  const auto targets = graft::ego::resolve_targets(s, {}, {"sofa_1", "tv_1", "bed_1"});
  const auto ranking = graft::ego::rank_frames(s, targets, p);
  size_t candidates = 0;
  for (size_t t = 0; t < s.frames().size(); ++t) {
    int count = 0;
    double sum = 0;
    for (const auto* target : targets) {
      const auto view = graft::ego::score_object(s, *target, s.frames()[t], p);
      count += view.visible;
      sum += view.visible ? view.score : 0.0;
    }
    candidates += count > 0;
    const auto ranked = std::find_if(ranking.frames.begin(), ranking.frames.end(),
                                     [t](const graft::ego::RankedFrame& f) { return f.position == t; });
    if (count == 0) continue;  // with k = frame count, every candidate frame is in the ranking
    ASSERT_NE(ranked, ranking.frames.end()) << "frame " << t;
    EXPECT_EQ(ranked->visible_targets, count) << "frame " << t;
    EXPECT_EQ(ranked->score, sum) << "frame " << t;
  }
  EXPECT_EQ(ranking.candidate_frames, candidates);
  EXPECT_GT(candidates, n / 4);
}

}  // namespace
