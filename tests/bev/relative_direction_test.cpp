// Algorithm A1 checked on the decoded image's geometry, not golden images.
#include <opencv2/imgproc.hpp>
#include <set>

#include "bev_test_util.h"
#include "wire/wire.h"

namespace graft::bev {
namespace {

using namespace testing;

scene::Scene living_room() {
  return make_scene({floor_object("stove_1", "stove", 1.0, 2.0, 0.8, 0.6, 10),
                     floor_object("sofa_1", "sofa", 4.0, -1.0, 2.0, 0.9, -35),
                     floor_object("tv_1", "tv", -1.0, -1.5, 1.0, 0.3, 60),
                     floor_object("table_1", "table", 3.0, 3.5, 2.0, 1.0, 25),
                     floor_object("chair_1", "chair", -0.5, 3.5, 0.5, 0.5),
                     floor_object("chair_2", "chair", 5.0, 2.0, 0.5, 0.5, 45)});
}

RelativeDirectionRequest stove_sofa_tv() { return direction_request("stove", "sofa", "tv"); }

RelativeDirectionRequest whole_scene(RelativeDirectionRequest r) {
  r.classes = {kEveryClass};
  return r;
}

const CanvasLimits kLimits{2000, 2000};

TEST(RelativeDirection, KeyCoordinatesLandOnEachObjectsFill) {
  const scene::Scene scene = living_room();
  const RelativeDirectionResult r = render_relative_direction(scene, whole_scene(stove_sofa_tv()), kLimits);
  const cv::Mat img = decode(r.image);
  ASSERT_EQ(img.cols, 640);
  ASSERT_EQ(img.rows, 480);
  ASSERT_EQ(r.key.size(), scene.objects().size());
  for (const Mark& m : r.key) {
    const scene::ObjectNode& o = scene.get_object(m.object_id);
    EXPECT_TRUE(m.position.isApprox(r.transform.to_observer(o.box.center.head<2>())));
    EXPECT_EQ(pixel_at(img, r.transform.to_pixel(m.position)), bgr(m.fill_rgb)) << m.name;
    // The blob of that colour is centred where the key says (the box centre);
    // the arrowhead legitimately covers part of the target's box.
    const auto blob = pixels_of(img, bgr(m.fill_rgb));
    ASSERT_GT(blob.size(), 50u) << m.name;
    if (m.object_id == r.target_id) continue;
    EXPECT_LT((centroid(blob) - r.transform.to_pixel(m.position)).norm(), 1.5) << m.name;
  }
}

TEST(RelativeDirection, MarksAndLabelsFollowThePaper) {
  const RelativeDirectionResult r = render_relative_direction(living_room(), whole_scene(stove_sofa_tv()), kLimits);
  EXPECT_EQ(r.key[0].name, "stove");
  EXPECT_EQ(r.key[1].name, "sofa");
  EXPECT_EQ(r.key[2].name, "tv");
  EXPECT_EQ(r.key[0].number, 1);
  EXPECT_TRUE(r.key[0].position.isZero(1e-12));  // the observer stands at the origin
  EXPECT_EQ(mark_named(r.key, "chair#2").object_id, "chair_2");
  EXPECT_NE(r.prompt.find("    1 stove: [+0.0, +0.0]\n"), std::string::npos) << r.prompt;
  EXPECT_NE(r.prompt.find("dashed dark-blue arrow"), std::string::npos);
  const double sofa_y = r.key[1].position.y();
  char line[64];
  std::snprintf(line, sizeof line, "    2 sofa: [+0.0, %+.1f]\n", sofa_y);
  EXPECT_NE(r.prompt.find(line), std::string::npos) << r.prompt;
  std::set<std::array<std::uint8_t, 3>> colours;
  for (const Mark& m : r.key) colours.insert(m.fill_rgb);
  EXPECT_EQ(colours.size(), r.key.size()) << "fill colours must be distinct";
}

TEST(RelativeDirection, FacingObjectIsStraightAboveStanding) {
  const RelativeDirectionResult r = render_relative_direction(living_room(), stove_sofa_tv(), kLimits);
  const cv::Mat img = decode(r.image);
  const Vec2 standing = centroid(pixels_of(img, bgr(r.key[0].fill_rgb)));
  const Vec2 facing = centroid(pixels_of(img, bgr(r.key[1].fill_rgb)));
  EXPECT_NEAR(facing.x(), standing.x(), 1.5);
  EXPECT_LT(facing.y(), standing.y() - 50);
  EXPECT_NEAR(r.key[1].position.x(), 0.0, 1e-9);
  EXPECT_NEAR(r.key[1].position.y(), std::hypot(3.0, 3.0), 1e-9);
}

TEST(RelativeDirection, DashedArrowRunsFromStandingToTarget) {
  const RelativeDirectionResult r = render_relative_direction(living_room(), stove_sofa_tv(), kLimits);
  const cv::Mat img = decode(r.image);
  const auto arrow = pixels_of(img, cv::Vec3b(139, 0, 0));
  ASSERT_GT(arrow.size(), 40u);
  const Vec2 from = r.transform.to_pixel(r.key[0].position), to = r.transform.to_pixel(r.key[2].position);
  const Vec2 u = (to - from).normalized();
  double first = 1e9, last = -1e9;
  int covered = 0;
  for (const cv::Point& p : arrow) {
    const Vec2 d = Vec2(p.x, p.y) - from;
    const double along = d.dot(u), across = std::fabs(u.x() * d.y() - u.y() * d.x());
    EXPECT_LT(across, 7.0) << "arrow pixel off the standing->target line";
    first = std::min(first, along);
    last = std::max(last, along);
    covered += across < 1.5;
  }
  EXPECT_LT(first, 10.0) << "the arrow starts at the standing object";
  EXPECT_NEAR(last, (to - from).norm(), 10.0) << "the arrow ends at the target";
  // Dashed: on-line pixels cover much of the length, but with gaps.
  const double length = (to - from).norm();
  EXPECT_GT(covered, 0.5 * length);
  EXPECT_LT(covered, 2.5 * length);
  const Vec2 mid_gap = from + u * (6 + 9 + 2.5);  // inside the first gap between dashes
  EXPECT_NE(pixel_at(img, mid_gap), cv::Vec3b(139, 0, 0));
}

TEST(RelativeDirection, ProportionsSurviveRotation) {
  // A 2 m x 1 m table yawed 17 degrees in a view rotated by another 45 - 90.
  const scene::Scene scene = make_scene({floor_object("lamp_1", "lamp", 0, 0, 0.3, 0.3),
                                         floor_object("door_1", "door", 1, 1, 0.9, 0.1, 45),
                                         floor_object("plant_1", "plant", -1, 0.5, 0.3, 0.3),
                                         floor_object("table_1", "table", 2.5, -2, 2.0, 1.0, 17)});
  RelativeDirectionRequest request = direction_request("lamp", "door", "plant");
  request.classes = {"table"};
  const RelativeDirectionResult r = render_relative_direction(scene, request, kLimits);
  const cv::Mat img = decode(r.image);
  const auto blob = pixels_of(img, bgr(mark_named(r.key, "table").fill_rgb));
  const cv::RotatedRect rect = cv::minAreaRect(blob);
  const double longer = std::max(rect.size.width, rect.size.height);
  const double shorter = std::min(rect.size.width, rect.size.height);
  EXPECT_NEAR(longer / shorter, 2.0, 0.06);
  EXPECT_NEAR(longer, 2.0 * r.transform.scale, 3.0);  // the one uniform scale
  EXPECT_NEAR(shorter, 1.0 * r.transform.scale, 3.0);
}

TEST(RelativeDirection, ViewFitsTheDrawnObjectsWithAMargin) {
  RelativeDirectionRequest request = whole_scene(stove_sofa_tv());
  request.width = 300;
  request.height = 900;
  const RelativeDirectionResult r = render_relative_direction(living_room(), request, kLimits);
  const cv::Mat img = decode(r.image);
  ASSERT_EQ(img.cols, 300);
  ASSERT_EQ(img.rows, 900);
  double lo_x = 1e9, hi_x = -1e9;
  for (const Mark& m : r.key) {
    for (const cv::Point& p : pixels_of(img, bgr(m.fill_rgb))) {
      lo_x = std::min<double>(lo_x, p.x);
      hi_x = std::max<double>(hi_x, p.x);
    }
  }
  EXPECT_GE(lo_x, 4);
  EXPECT_LE(hi_x, 296);
  EXPECT_GT(hi_x - lo_x, 0.8 * 300) << "the width-limited view uses the canvas";
}

TEST(RelativeDirection, ClassesLimitWhatIsDrawn) {
  RelativeDirectionRequest request = stove_sofa_tv();
  request.classes = {"Chairs"};
  const RelativeDirectionResult r = render_relative_direction(living_room(), request, kLimits);
  std::vector<std::string> names;
  for (const Mark& m : r.key) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"stove", "sofa", "tv", "chair#1", "chair#2"}));
  const cv::Mat img = decode(r.image);
  EXPECT_TRUE(pixels_of(img, bgr(r.key[4].fill_rgb)).size() > 20u);
}

TEST(RelativeDirection, OnlyTheThreeRolesUnlessAsked) {
  const scene::Scene scene = living_room();
  const RelativeDirectionResult roles = render_relative_direction(scene, stove_sofa_tv(), kLimits);
  ASSERT_EQ(roles.key.size(), 3u) << "the paper's selective view: standing, facing, target";
  const RelativeDirectionResult all = render_relative_direction(scene, whole_scene(stove_sofa_tv()), kLimits);
  ASSERT_EQ(all.key.size(), scene.objects().size());
  const cv::Mat img = decode(roles.image);
  for (size_t i = 0; i < all.key.size(); ++i)
    EXPECT_EQ(pixels_of(img, bgr(all.key[i].fill_rgb)).empty(), i >= 3) << all.key[i].name;
  RelativeDirectionRequest with_chairs = whole_scene(stove_sofa_tv());
  with_chairs.classes.push_back("chair");
  EXPECT_EQ(render_relative_direction(scene, with_chairs, kLimits).key.size(), scene.objects().size())
      << "'*' beside a class still draws everything, once";
}

TEST(RelativeDirection, ReadingMatchesTheObserverFrame) {
  // By hand: standing at the stove (1, 2) facing the sofa (4, -1), front is
  // f = (1, -1) / sqrt(2) and right is (-1, -1) / sqrt(2). The tv (-1, -1.5) is
  // v = (-2, -3.5) away: right v.r = 5.5 / sqrt(2), front v.f = 1.5 / sqrt(2).
  // Counter-clockwise from the front, atan2(-5.5, 1.5) = -74.7448813 deg.
  const RelativeDirectionResult r = render_relative_direction(living_room(), stove_sofa_tv(), kLimits);
  const Vec2 t = r.key[2].position;
  EXPECT_NEAR(t.x(), 5.5 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(t.y(), 1.5 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.reading.angle_deg, 360 - 74.7448813, 1e-6);
  EXPECT_EQ(r.reading.hard, "front-right");
  EXPECT_EQ(r.reading.medium, "right");
  EXPECT_EQ(r.reading.easy, "right");
}

TEST(RelativeDirection, AngleAndVariants) {
  const Vec2 o(0, 0), north(0, 1);
  EXPECT_NEAR(relative_direction_angle(o, north, Vec2(-1, 0)), 90.0, 1e-12);
  EXPECT_NEAR(relative_direction_angle(o, north, Vec2(1, 0)), 270.0, 1e-12);
  EXPECT_NEAR(relative_direction_angle(o, north, Vec2(0, 5)), 0.0, 1e-12);
  EXPECT_NEAR(relative_direction_angle(Vec2(2, 2), Vec2(3, 2), Vec2(2, 1)), 270.0, 1e-12);
  struct Case { double angle; const char *hard, *medium, *easy; };
  for (const Case& c : {Case{0, "front-left", "left", "left"}, Case{89.9, "front-left", "left", "left"},
                        Case{90, "back-left", "left", "left"}, Case{134.9, "back-left", "left", "left"},
                        Case{135, "back-left", "back", "left"}, Case{180, "back-right", "back", "right"},
                        Case{224.9, "back-right", "back", "right"}, Case{225, "back-right", "right", "right"},
                        Case{270, "front-right", "right", "right"}, Case{359.9, "front-right", "right", "right"}}) {
    const RelativeDirectionReading r = read_relative_direction(c.angle);
    EXPECT_EQ(r.hard, c.hard) << c.angle;
    EXPECT_EQ(r.medium, c.medium) << c.angle;
    EXPECT_EQ(r.easy, c.easy) << c.angle;
  }
}

TEST(RelativeDirection, BadInputGetsTheRightError) {
  const scene::Scene scene = living_room();
  using Case = BadInput<RelativeDirectionRequest>;
  using R = RelativeDirectionRequest;
  auto render = [&](const R& r) { render_relative_direction(scene, r, kLimits); };
  expect_errors<R>(stove_sofa_tv(), render,
                   {Case{"unknown target class", [](R& r) { r.target = "piano"; }, ErrorKind::NotFound, "piano"},
                    Case{"unknown standing class", [](R& r) { r.standing = "piano"; }, ErrorKind::NotFound, "piano"},
                    Case{"unknown class to draw", [](R& r) { r.classes = {"chair", "harp"}; }, ErrorKind::NotFound, "harp"},
                    Case{"unknown class beside '*'", [](R& r) { r.classes = {"*", "harp"}; }, ErrorKind::NotFound, "harp"},
                    Case{"standing equal to facing", [](R& r) { r.facing = "stove"; }, ErrorKind::BadArgument, "same object"},
                    Case{"standing equal to facing, by id", [](R& r) { r.facing = "stove_1"; }, ErrorKind::BadArgument, "same object"},
                    Case{"target at the standing position", [](R& r) { r.target = "stove"; }, ErrorKind::BadArgument, "'target'"},
                    Case{"missing facing", [](R& r) { r.facing = ""; }, ErrorKind::BadArgument, "'facing'"},
                    Case{"a class with two distinct instances", [](R& r) { r.target = "chair"; }, ErrorKind::BadArgument,
                         "chair_1, chair_2"},
                    Case{"zero width", [](R& r) { r.width = 0; }, ErrorKind::BadArgument, "'width'"},
                    Case{"zero height", [](R& r) { r.height = 0; }, ErrorKind::BadArgument, "'height'"},
                    Case{"width over the configured maximum", [](R& r) { r.width = 2001; }, ErrorKind::BadArgument, "2000"},
                    Case{"negative height", [](R& r) { r.height = -480; }, ErrorKind::BadArgument, "'height'"}});

  RelativeDirectionRequest by_id = stove_sofa_tv();
  by_id.target = "chair_2";
  EXPECT_EQ(outcome([&] { render(by_id); }).kind, std::nullopt) << "an object id picks one instance";
  try {
    RelativeDirectionRequest r = stove_sofa_tv();
    r.target = "chair";
    render(r);
    FAIL() << "an ambiguous target must be refused";
  } catch (const Error& e) {
    EXPECT_EQ(graft::wire::to_json(e.details())["field"], "target");
    EXPECT_EQ(graft::wire::to_json(e.details())["instance_ids"], nlohmann::json({"chair_1", "chair_2"}));
  }
}

TEST(RelativeDirection, CoincidingDuplicateBoxesResolveToTheFirst) {
  // VSI-Bench meta repeats some boxes verbatim (one printer listed twice).
  scene::Scene scene = make_scene({floor_object("printer_1", "printer", 0, 0, 0.4, 0.3),
                                   floor_object("printer_2", "printer", 0, 0, 0.4, 0.3),
                                   floor_object("door_1", "door", 0, 3, 1, 0.1),
                                   floor_object("fan_1", "fan", -2, 1, 0.3, 0.3)});
  RelativeDirectionRequest r = direction_request("printer", "door", "fan");
  const RelativeDirectionResult result = render_relative_direction(scene, r, kLimits);
  EXPECT_EQ(result.standing_id, "printer_1");
  EXPECT_EQ(result.reading.hard, "front-left");
}

TEST(RelativeDirection, ManyObjectsGetDistinctColours) {
  std::vector<scene::ObjectNode> objects;
  for (int i = 0; i < 40; ++i)
    objects.push_back(floor_object("o" + std::to_string(i), "thing " + std::to_string(i), (i % 8) * 1.5,
                                   (i / 8) * 1.5, 0.6, 0.4, i * 9.0));
  const scene::Scene scene = make_scene(objects);
  RelativeDirectionRequest r = whole_scene(direction_request("o0", "o7", "o33"));
  r.width = 1200;
  r.height = 900;
  const RelativeDirectionResult result = render_relative_direction(scene, r, kLimits);
  const cv::Mat img = decode(result.image);
  std::set<std::array<std::uint8_t, 3>> colours;
  for (const Mark& m : result.key) {
    colours.insert(m.fill_rgb);
    EXPECT_EQ(pixel_at(img, result.transform.to_pixel(m.position)), bgr(m.fill_rgb)) << m.name;
  }
  EXPECT_EQ(colours.size(), 40u);
}

}  // namespace
}  // namespace graft::bev
