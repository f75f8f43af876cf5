// The egocentric module against real rendered frames: the bundled sample
// apartment (data/sample/apartment, written by graft-scenegen) and generated
// walks. The generator's ray caster says which surface is nearest at a pixel;
// the decoded images must agree, and the ranking must pick frames that show
// the object large and central.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "ego/ego.h"
#include "scenegen.h"
#include "wire/wire.h"
#include "temp_dir.h"

namespace {

namespace fs = std::filesystem;
namespace sg = graft::scenegen;
using graft::ego::Params;
using graft::geometry::Vec2;
using graft::geometry::Vec3;

const fs::path kSceneFile = fs::path(GRAFT_SAMPLE_DIR) / "apartment" / "scene.json";

class SampleApartment : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    apartment_ = new sg::Apartment(sg::build_apartment());
    auto scenes = graft::scene::load_scene_file(kSceneFile);
    ASSERT_EQ(scenes.size(), 1u);
    scene_ = new graft::scene::Scene(graft::scene::with_vocabulary(
        scenes.front(),
        std::make_shared<const graft::scene::ClassVocabulary>(graft::scene::ClassVocabulary::with_default_synonyms())));
  }
  static void TearDownTestSuite() {
    delete apartment_;
    delete scene_;
  }
  static cv::Mat image(const graft::scene::Frame& frame) {
    const fs::path file = graft::ego::frame_image_file(*scene_, frame.index);
    cv::Mat m = cv::imread(file.string(), cv::IMREAD_COLOR);
    EXPECT_FALSE(m.empty()) << file;
    return m;
  }
  static size_t surface_of(const std::string& object_id) {
    for (size_t i = 0; i < apartment_->surfaces.size(); ++i)
      if (apartment_->surfaces[i].id == object_id) return i;
    ADD_FAILURE() << "no surface " << object_id;
    return 0;
  }
  // The same surface and face at the pixel and its 8 neighbours: the pixel is
  // well inside one face, away from rasterisation edges.
  static std::optional<sg::SurfaceHit> interior_hit(const graft::geometry::PinholeCamera& camera, int u, int v) {
    if (u < 1 || v < 1 || u >= camera.width - 1 || v >= camera.height - 1) return std::nullopt;
    const auto centre = sg::nearest_surface(apartment_->surfaces, camera, Vec2(u, v));
    if (!centre) return std::nullopt;
    for (int dv = -1; dv <= 1; ++dv)
      for (int du = -1; du <= 1; ++du) {
        const auto hit = sg::nearest_surface(apartment_->surfaces, camera, Vec2(u + du, v + dv));
        if (!hit || hit->surface != centre->surface || hit->face != centre->face) return std::nullopt;
      }
    return centre;
  }
  // Share of the frame's pixels that show the surface (the render's id mask,
  // itself checked against ray casts by the pixel tests).
  static double pixel_share(size_t frame_position, size_t surface) {
    static std::map<size_t, cv::Mat> cache;
    auto it = cache.find(frame_position);
    if (it == cache.end())
      it = cache.emplace(frame_position, sg::render_surface_ids(apartment_->surfaces, scene_->frames()[frame_position].camera)).first;
    return cv::countNonZero(it->second == static_cast<int>(surface)) / static_cast<double>(it->second.total());
  }
  // Whether some ray through a 3-pixel grid over the box's projected corners
  // (clipped to the image) hits the surface first.
  static bool seen_by_rays(const graft::geometry::PinholeCamera& camera, size_t surface) {
    double u0 = camera.width, v0 = camera.height, u1 = 0, v1 = 0;
    for (const Vec3& corner : apartment_->surfaces[surface].box.corners()) {
      const auto p = camera.project(corner);
      if (!p) return true;  // partly behind the camera: the bound is unknown; not checked
      u0 = std::min(u0, p->x()), v0 = std::min(v0, p->y()), u1 = std::max(u1, p->x()), v1 = std::max(v1, p->y());
    }
    for (double v = std::max(0.0, v0); v <= std::min<double>(camera.height - 1, v1); v += 3)
      for (double u = std::max(0.0, u0); u <= std::min<double>(camera.width - 1, u1); u += 3) {
        const auto hit = sg::nearest_surface(apartment_->surfaces, camera, Vec2(std::round(u), std::round(v)));
        if (hit && hit->surface == surface) return true;
      }
    return false;
  }

  static sg::Apartment* apartment_;
  static graft::scene::Scene* scene_;
};
sg::Apartment* SampleApartment::apartment_ = nullptr;
graft::scene::Scene* SampleApartment::scene_ = nullptr;

TEST_F(SampleApartment, IsAFurnishedMultiRoomApartmentWithAWalk) {
  EXPECT_GE(scene_->rooms().size(), 2u);
  EXPECT_GE(scene_->objects().size(), 24u);
  EXPECT_GE(scene_->frames().size(), 200u);
  EXPECT_LE(scene_->frames().size(), 300u);
  EXPECT_EQ(scene_->instances_of("chair").size(), 5u);
  for (const auto& room : scene_->rooms()) EXPECT_EQ(room.polygon.size(), 4u) << room.id;
  for (const auto& object : scene_->objects()) {
    EXPECT_TRUE(nlohmann::json::parse(object.attributes).contains("color")) << object.id;
    EXPECT_FALSE(object.room_id.empty()) << object.id;
  }
  // A hand-held walk: the camera moves less than 0.2 m and turns less than
  // 20 degrees between consecutive frames, and time advances evenly.
  for (size_t i = 1; i < scene_->frames().size(); ++i) {
    const auto& a = scene_->frames()[i - 1];
    const auto& b = scene_->frames()[i];
    EXPECT_LT((b.camera.center - a.camera.center).norm(), 0.2) << i;
    EXPECT_GT(a.camera.optical_axis().dot(b.camera.optical_axis()), std::cos(20 * M_PI / 180)) << i;
    EXPECT_NEAR(b.timestamp - a.timestamp, 0.25, 1e-9);
  }
}

TEST_F(SampleApartment, IsExactlyWhatTheGeneratorWrites) {
  // The committed scene.json equals a fresh in-memory generation with the default seed.
  sg::Apartment fresh = sg::build_apartment();
  graft::scene::SceneBuilder walked(fresh.scene);
  walked.frames() = sg::plan_walk(sg::apartment_tour(fresh), sg::WalkOptions());
  const graft::scene::Scene generated = sg::with_rendered_visible_frames(walked.build(), fresh.surfaces);
  std::ifstream in(kSceneFile);
  EXPECT_EQ(graft::wire::to_json(generated), nlohmann::json::parse(in));
  // And the committed images are the renders of those poses, pixel for pixel.
  for (size_t i : {size_t{0}, scene_->frames().size() / 2, scene_->frames().size() - 1}) {
    const cv::Mat rendered = sg::render_frame(apartment_->surfaces, scene_->frames()[i].camera);
    const cv::Mat stored = image(scene_->frames()[i]);
    ASSERT_EQ(stored.size(), rendered.size());
    EXPECT_EQ(cv::norm(rendered, stored, cv::NORM_INF), 0.0) << "frame " << i;
  }
}

TEST_F(SampleApartment, ObjectColourAtItsProjectedCentreWhereItIsTheNearestSurface) {
  int checked = 0, occluded = 0;
  for (const auto& frame : scene_->frames()) {
    const cv::Mat img = image(frame);
    for (const auto& object : scene_->objects()) {
      const auto centre = frame.camera.project(object.box.center);
      if (!centre || !frame.camera.in_image(*centre)) continue;
      const int u = static_cast<int>(std::lround(centre->x())), v = static_cast<int>(std::lround(centre->y()));
      const auto hit = interior_hit(frame.camera, u, v);
      if (!hit) continue;
      const sg::Surface& nearest = apartment_->surfaces[hit->surface];
      // Whatever is nearest is what the pixel shows; when that is the object
      // itself, the pixel has the object's colour.
      EXPECT_EQ(img.at<cv::Vec3b>(v, u), sg::face_colour(nearest, hit->face))
          << "frame " << frame.index << " object " << object.id << " nearest " << nearest.id;
      if (nearest.id == object.id) ++checked;
      else ++occluded;
    }
  }
  EXPECT_GE(checked, 500);   // the walk shows objects often enough for this to mean something
  EXPECT_GE(occluded, 20);   // and occlusion (walls, furniture in front) is exercised too
}

TEST_F(SampleApartment, EveryInteriorPixelShowsItsNearestSurface) {
  int checked = 0;
  for (size_t i = 0; i < scene_->frames().size(); i += 12) {
    const auto& frame = scene_->frames()[i];
    const cv::Mat img = image(frame);
    for (int v = 3; v < frame.camera.height; v += 9)
      for (int u = 3; u < frame.camera.width; u += 9) {
        const auto hit = interior_hit(frame.camera, u, v);
        if (!hit) continue;
        ASSERT_EQ(img.at<cv::Vec3b>(v, u), sg::face_colour(apartment_->surfaces[hit->surface], hit->face))
            << "frame " << frame.index << " pixel " << u << "," << v;
        ++checked;
      }
  }
  EXPECT_GE(checked, 10000);
}

TEST_F(SampleApartment, TopRankedFrameShowsTheObjectLargeAndCentral) {
  for (const char* id : {"sofa", "tv", "fridge", "dining_table", "bed", "wardrobe", "toilet", "bathtub"}) {
    const auto targets = graft::ego::resolve_targets(*scene_, {}, {id});
    Params p;
    p.k = 1;
    const auto ranking = graft::ego::rank_frames(*scene_, targets, p);
    ASSERT_FALSE(ranking.fallback) << id;
    const auto& best = scene_->frames()[ranking.frames[0].position];
    const auto& view = ranking.frames[0].targets[0];
    ASSERT_TRUE(view.anchor_pixel) << id;
    // Central (the anchor within a third of the half-diagonal of the image
    // centre), and mostly framed.
    EXPECT_GT(view.centrality, 2.0 / 3.0) << id;
    EXPECT_GE(view.corners_in_image, 6) << id;
    // Large: at least 5% of the image, and at least 90% of the median image
    // share over the other well-framed views (the score trades a little size
    // for centrality within a stop, never much).
    const size_t surface = surface_of(id);
    std::vector<double> shares;
    for (size_t t = 0; t < scene_->frames().size(); ++t) {
      const auto v = graft::ego::score_object(*scene_, *targets[0], scene_->frames()[t], Params());
      if (v.visible && v.corners_in_image >= 6) shares.push_back(pixel_share(t, surface));
    }
    std::nth_element(shares.begin(), shares.begin() + shares.size() / 2, shares.end());
    const double top = pixel_share(ranking.frames[0].position, surface);
    EXPECT_GT(top, 0.05) << id;
    EXPECT_GE(top, 0.9 * shares[shares.size() / 2]) << id;
    // And the pixel at the object's anchor shows the object.
    const auto hit = sg::nearest_surface(apartment_->surfaces, best.camera, *view.anchor_pixel);
    ASSERT_TRUE(hit) << id;
    EXPECT_EQ(apartment_->surfaces[hit->surface].id, id);
  }
}

TEST_F(SampleApartment, AppearanceOrderFollowsTheTourThroughTheRooms) {
  // The tour visits the living room, then the bathroom, then the bedroom.
  const auto order = graft::ego::appearance_order(*scene_, {"bed", "toilet", "sofa", "refrigerator"}, Params());
  std::vector<std::string> classes;
  for (const auto& c : order.classes) classes.push_back(c.query);
  EXPECT_EQ(classes, (std::vector<std::string>{"sofa", "refrigerator", "toilet", "bed"}));
  EXPECT_FALSE(order.has_ties);
  EXPECT_TRUE(order.never_seen.empty());
}

TEST_F(SampleApartment, GivenVisibleFramesAreWhereTheObjectShows) {
  // The generator's V_i come from its instance masks: in a listed frame some
  // ray hits the object; and some frames pass the box gate while a wall hides
  // the object (the wardrobe behind the living-room wall), which V_i excludes.
  int occluded_gate_passes = 0;
  for (const auto& object : scene_->objects()) {
    ASSERT_TRUE(object.visible_frames_given) << object.id;
    const size_t surface = surface_of(object.id);
    for (const auto& frame : scene_->frames()) {
      const auto& given = scene_->visible_frames_of(object);
      const bool listed = std::count(given.begin(), given.end(), frame.index) > 0;
      if (listed) {
        EXPECT_TRUE(seen_by_rays(frame.camera, surface)) << object.id << " frame " << frame.index;
        continue;
      }
      graft::scene::ObjectNode unlisted = object;
      unlisted.visible_frames_given = false;
      const auto view = graft::ego::score_object(*scene_, unlisted, frame, Params());
      if (!view.visible || !view.anchor_is_center) continue;
      const auto hit = sg::nearest_surface(apartment_->surfaces, frame.camera, *view.anchor_pixel);
      if (hit && apartment_->surfaces[hit->surface].id != object.id) ++occluded_gate_passes;
    }
  }
  EXPECT_GE(occluded_gate_passes, 10);
}

TEST_F(SampleApartment, StoreComputesVisibleFrameSetsWhenTheFileHasNone) {
  const graft::testing::TempDir temp("ego-visible");
  const fs::path& dir = temp.path();
  std::ifstream in(kSceneFile);
  nlohmann::json doc = nlohmann::json::parse(in);
  for (auto& object : doc["objects"]) object.erase("visible_frames");
  std::ofstream(dir / "scene.json") << doc.dump();
  graft::scene::StoreOptions options;
  options.complete_scene = [](const graft::scene::Scene& s) { return graft::ego::compute_visible_frames(s, Params()); };
  const auto store = graft::scene::SceneStore::load({dir / "scene.json"}, options);
  ASSERT_TRUE(store->failures().empty());
  const auto computed = store->get("apartment");
  int with_views = 0;
  for (const auto& object : computed->objects()) {
    EXPECT_FALSE(object.visible_frames_given);
    std::vector<int> expected;
    for (const auto& frame : computed->frames())
      if (graft::ego::score_object(*computed, object, frame, Params()).visible) expected.push_back(frame.index);
    EXPECT_EQ(computed->visible_frames_of(object).to_vector(), expected) << object.id;
    with_views += !expected.empty();
  }
  EXPECT_GE(with_views, 25);  // the walk sees most of the apartment
}

// The apartment's walk arriving in uneven batches, as a robot streams it:
// after each append the incrementally extended V_i equal the full
// computation on the frames so far, exactly, and the objects are never copied.
TEST_F(SampleApartment, VisibleFramesExtendedBatchByBatchEqualTheFullComputation) {
  graft::scene::SceneBuilder ungiven(*scene_);
  for (auto& object : ungiven.objects()) object.visible_frames_given = false;
  ungiven.objects()[3].visible_frames_given = true;  // one keeps its given set
  graft::scene::Scene whole = ungiven.build();
  whole = graft::scene::with_visible_frames(whole, graft::ego::compute_visible_frames(whole, Params()));
  const std::vector<graft::scene::Frame> walk = whole.frames().to_vector();

  graft::scene::SceneBuilder first_frame(whole);
  first_frame.frames() = std::vector<graft::scene::Frame>(walk.begin(), walk.begin() + 1);
  graft::scene::Scene current = first_frame.build();
  current = graft::scene::with_visible_frames(current, graft::ego::compute_visible_frames(current, Params()));
  const graft::scene::ObjectNode* nodes = current.objects().data();
  for (size_t end : {2, 3, 17, 18, 80, 81, 82, 150}) {
    end = std::min(end, walk.size());
    const size_t first = current.frames().size();
    current = graft::scene::with_frames_appended(current, std::vector<graft::scene::Frame>(
                                                              walk.begin() + static_cast<std::ptrdiff_t>(first),
                                                              walk.begin() + static_cast<std::ptrdiff_t>(end)));
    current = graft::scene::with_visible_frames(current, graft::ego::extend_visible_frames(current, first, Params()));
  }
  current = graft::scene::with_frames_appended(
      current, std::vector<graft::scene::Frame>(walk.begin() + static_cast<std::ptrdiff_t>(current.frames().size()), walk.end()));
  current = graft::scene::with_visible_frames(current, graft::ego::extend_visible_frames(current, 150, Params()));

  ASSERT_EQ(current.frames().size(), walk.size());
  EXPECT_EQ(current.objects().data(), nodes);
  int with_views = 0;
  for (const auto& object : current.objects()) {
    EXPECT_EQ(current.visible_frames_of(object), whole.visible_frames_of(object)) << object.id;
    with_views += !current.visible_frames_of(object).empty();
  }
  EXPECT_GE(with_views, 25);
  EXPECT_EQ(current.visible_frames_of(current.objects()[3]).to_vector(),
            scene_->visible_frames_of(scene_->objects()[3]).to_vector());
}

// A generated walk whose visiting order is known by construction: a person
// stands still and turns to face a mug, then a vase 120 degrees to the left,
// then a clock another 120 degrees on; a box across the room is never faced.
TEST(GeneratedWalk, AppearanceOrderIsTheOrderTheCameraTurnsTo) {
  graft::scene::SceneBuilder s;
  s.id() = "turns";
  auto place = [&](const std::string& id, const std::string& label, double azimuth_deg, double radius) {
    graft::scene::ObjectNode o;
    o.id = id;
    o.label = label;
    const double a = azimuth_deg * M_PI / 180;
    o.box.center = Vec3(radius * std::cos(a), radius * std::sin(a), 1.0);
    o.box.extents = Vec3(0.3, 0.3, 0.3);
    s.objects().push_back(o);
    return o.box.center;
  };
  const Vec3 mug = place("mug_1", "mug", 0, 2.5), vase = place("vase_1", "vase", 120, 2.5),
             clock = place("clock_1", "clock", 240, 2.5);
  place("crate_1", "crate", 60, 9.0);  // in view on the way, but 9 m away
  const Vec3 eye(0, 0, 1.45);
  sg::WalkOptions options;
  options.seed = 11;
  s.frames() = sg::plan_walk({{eye, mug, 1.0}, {eye, vase, 1.0}, {eye, clock, 1.0}}, options);
  s.vocabulary() = std::make_shared<const graft::scene::ClassVocabulary>();
  const auto order = graft::ego::appearance_order(s.build(), {"clock", "crate", "mug", "vase"}, Params());
  std::vector<std::string> seen;
  for (const auto& c : order.classes)
    if (c.first_position) seen.push_back(c.query);
  EXPECT_EQ(seen, (std::vector<std::string>{"mug", "vase", "clock"}));
  EXPECT_EQ(order.never_seen, std::vector<std::string>{"crate"});
  EXPECT_EQ(*order.classes[0].first_position, 0u);
  // The vase appears during the turn, after the dwell on the mug and before the turn ends.
  EXPECT_GT(*order.classes[1].first_position, 4u);
}

TEST(GeneratedWalk, SameSeedSameWalkOtherSeedOtherShake) {
  const sg::Apartment apartment = sg::build_apartment();
  const auto tour = sg::apartment_tour(apartment);
  sg::WalkOptions a, b;
  b.seed = a.seed + 1;
  const auto w1 = sg::plan_walk(tour, a), w2 = sg::plan_walk(tour, a), w3 = sg::plan_walk(tour, b);
  ASSERT_EQ(w1.size(), w2.size());
  double moved = 0;
  for (size_t i = 0; i < w1.size(); ++i) {
    EXPECT_EQ(w1[i].camera.center, w2[i].camera.center);
    EXPECT_EQ(w1[i].camera.world_from_cam_rotation, w2[i].camera.world_from_cam_rotation);
    moved = std::max(moved, (w1[i].camera.center - w3[i].camera.center).norm());
  }
  EXPECT_GT(moved, 0.001);  // a different hand shake
  EXPECT_LT(moved, 0.1);    // on the same path
}

}  // namespace
