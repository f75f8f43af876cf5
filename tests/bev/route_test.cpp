// Algorithm A2: landmark resolution, heading rules, turns and the step list.
#include "bev_test_util.h"

namespace graft::bev {
namespace {

using namespace testing;

const CanvasLimits kLimits{2000, 2000};

// World points rotated by `yaw` about the origin, so the observer frame has
// real work to do.
geometry::Vec2 turned(double x, double y, double yaw_deg) {
  const double a = yaw_deg * M_PI / 180;
  return {std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y};
}

scene::ObjectNode at(const std::string& id, const std::string& label, const Vec2& p, double yaw = 0,
                     geometry::Vec3 normal = geometry::Vec3::UnitZ()) {
  return floor_object(id, label, p.x(), p.y(), 0.5, 0.4, yaw, normal);
}

// A 3 m square: start, north to a, east to b, south to c, west to the goal.
scene::Scene square(double yaw, bool clockwise) {
  const double s = clockwise ? 1 : -1;
  return make_scene({at("start_1", "bed", turned(0, 0, yaw)), at("a_1", "lamp", turned(0, 3, yaw)),
                     at("b_1", "desk", turned(3 * s, 3, yaw)), at("c_1", "shelf", turned(3 * s, 0, yaw)),
                     at("goal_1", "door", turned(0.6 * s, 0, yaw))});
}

RouteRequest square_route() { return route_request("bed", "lamp", {"lamp", "desk", "shelf"}, "door"); }

TEST(Route, SquareWalkTurnsTheSameWayThreeTimes) {
  for (bool clockwise : {true, false}) {
    const RouteResult r = render_route(square(37, clockwise), square_route(), kLimits);
    ASSERT_EQ(r.turns.size(), 4u);
    EXPECT_NEAR(r.turns[0].angle_deg, 0.0, 1e-9) << "already facing the first leg";
    for (size_t i = 1; i < 4; ++i) {
      EXPECT_NEAR(r.turns[i].angle_deg, clockwise ? -90.0 : 90.0, 1e-9);
      EXPECT_EQ(r.turns[i].turn, clockwise ? Turn::Right : Turn::Left);
    }
    EXPECT_EQ(r.heading_source, HeadingSource::StartToFacing);
  }
}

TEST(Route, StepListIsInTheInitialObserverFrame) {
  const RouteResult r = render_route(square(37, true), square_route(), kLimits);
  ASSERT_EQ(r.steps.size(), 4u);
  EXPECT_EQ(r.steps[0].text, "Step 1: Go forward to mark 2 (lamp) at (0.00, 3.00).");
  EXPECT_EQ(r.steps[1].text, "Step 2: Go forward to mark 3 (desk) at (3.00, 3.00).");
  EXPECT_EQ(r.steps[2].text, "Step 3: Go forward to mark 4 (shelf) at (3.00, 0.00).");
  EXPECT_EQ(r.steps[3].text, "Step 4: Go forward to mark 5 (door) at (0.60, 0.00).");
  EXPECT_NE(r.prompt.find("Object marks: 1=bed (anchor), 2=lamp, 3=desk, 4=shelf, 5=door (target)"),
            std::string::npos)
      << r.prompt;
  EXPECT_NE(r.prompt.find("  [turn left / turn right / turn back]\n  Step 2:"), std::string::npos);
}

TEST(Route, EveryObjectIsDrawnAsAMarkWhereTheMarksSay) {
  std::vector<scene::ObjectNode> objects = square(0, true).objects();
  objects.push_back(at("plant_1", "plant", Vec2(-1.5, 1.5)));
  const scene::Scene scene = make_scene(objects);
  const RouteResult r = render_route(scene, square_route(), kLimits);
  ASSERT_EQ(r.marks.size(), 6u);
  EXPECT_EQ(r.marks[5].name, "plant");
  const cv::Mat img = decode(r.image);
  for (const Mark& m : r.marks) {
    EXPECT_EQ(m.number, &m - r.marks.data() + 1);
    EXPECT_EQ(pixel_at(img, r.transform.to_pixel(m.position)), bgr(m.fill_rgb)) << m.name;
  }
  // Initial facing is up: the lamp is straight above the bed.
  const Vec2 bed = centroid(pixels_of(img, bgr(r.marks[0].fill_rgb)));
  const Vec2 lamp = centroid(pixels_of(img, bgr(r.marks[1].fill_rgb)));
  EXPECT_NEAR(bed.x(), lamp.x(), 1.5);
  EXPECT_LT(lamp.y(), bed.y() - 50);
}

TEST(Route, OutAndBackTurnsBack) {
  const scene::Scene scene = make_scene({at("sofa_1", "sofa", Vec2(1, 1)), at("tv_1", "tv", Vec2(3, 1.2)),
                                         at("rug_1", "rug", Vec2(-0.5, 0.9))});
  RouteRequest r = route_request("sofa", "tv", {"tv"}, "rug");
  const RouteResult result = render_route(scene, r, kLimits);
  ASSERT_EQ(result.turns.size(), 2u);
  EXPECT_GE(std::fabs(result.turns[1].angle_deg), 135.0);
  EXPECT_EQ(result.turns[1].turn, Turn::Back);
  EXPECT_EQ(result.turns[1].at, "tv");
}

TEST(Route, SameObjectFacingUsesTheNegatedNormal) {
  // The sofa's surface normal points east (+x world): standing at it and
  // facing it means looking west.
  const scene::Scene scene = make_scene({at("sofa_1", "sofa", Vec2(0, 0), 0, geometry::Vec3(1, 0, 0)),
                                         at("fire_1", "fireplace", Vec2(-2, 0)),
                                         at("stove_1", "stove", Vec2(0, 2))});
  RouteRequest r = route_request("sofa", "Sofa", {}, "fireplace");
  const RouteResult result = render_route(scene, r, kLimits);
  EXPECT_EQ(result.heading_source, HeadingSource::StartNormal);
  EXPECT_NEAR(result.turns[0].angle_deg, 0.0, 1e-9) << "the fireplace is straight ahead";
  EXPECT_TRUE(mark_named(result.marks, "fireplace").position.isApprox(Vec2(0, 2)));
  EXPECT_TRUE(mark_named(result.marks, "stove").position.isApprox(Vec2(2, 0))) << "north is to the right";

  r.target = "stove";
  EXPECT_EQ(render_route(scene, r, kLimits).turns[0].turn, Turn::Right);
}

TEST(Route, BackToTheFacingObjectReversesTheHeading) {
  // "Beginning at the refrigerator, with your back to the fridge": its front
  // faces north (+y), so the walk starts northwards.
  const scene::Scene scene = make_scene({at("fridge_1", "refrigerator", Vec2(0, 0), 0, geometry::Vec3(0, 1, 0)),
                                         at("island_1", "island", Vec2(0, 3)), at("tv_1", "tv", Vec2(3, 0))});
  RouteRequest r = route_request("refrigerator", "fridge", {}, "island", FacingMode::BackTo);
  const RouteResult same = render_route(scene, r, kLimits);
  EXPECT_EQ(heading_source_name(same.heading_source, same.heading_reversed), "start_normal_reversed");
  EXPECT_NEAR(same.turns[0].angle_deg, 0.0, 1e-9);

  // With your back to the tv (east of you), you face west: the island (north) is to the right.
  r.facing = "tv";
  const RouteResult away = render_route(scene, r, kLimits);
  EXPECT_EQ(heading_source_name(away.heading_source, away.heading_reversed), "start_to_facing_reversed");
  EXPECT_NEAR(away.turns[0].angle_deg, -90.0, 1e-9);
  EXPECT_EQ(away.turns[0].turn, Turn::Right);
  EXPECT_TRUE(mark_named(away.marks, "tv").position.isApprox(Vec2(0, -3))) << "the tv is behind";
}

TEST(Route, SameObjectWithoutHorizontalNormalLooksAwayFromTheSceneCentroid) {
  const scene::Scene scene = make_scene({at("toilet_1", "toilet", Vec2(0, 0)), at("sink_1", "sink", Vec2(2, 0)),
                                         at("tub_1", "tub", Vec2(4, 0))});
  RouteRequest r = route_request("toilet", "toilet", {}, "tub");
  const RouteResult result = render_route(scene, r, kLimits);
  EXPECT_EQ(result.heading_source, HeadingSource::AwayFromSceneCentroid);
  EXPECT_EQ(result.turns[0].turn, Turn::Back);
}

TEST(Route, AbsentLandmarkIsEstimatedNeverRejected) {
  const scene::Scene scene = make_scene({at("fridge_1", "refrigerator", Vec2(0, 0)),
                                         at("island_1", "counter", Vec2(0, 2)),
                                         at("shelf_1", "shelf", Vec2(4, 2))});
  RouteRequest r = route_request("fridge", "counter", {"counter", "column"}, "shelf");
  const RouteResult result = render_route(scene, r, kLimits);
  const Mark& column = mark_named(result.marks, "column");
  EXPECT_TRUE(column.estimated);
  EXPECT_TRUE(column.object_id.empty());
  EXPECT_NE(column.estimate_note.find("not in the scene graph"), std::string::npos);
  EXPECT_TRUE(column.position.isApprox(Vec2(2, 2))) << "halfway between its resolved neighbours";
  EXPECT_TRUE(result.steps[1].estimated);
  EXPECT_EQ(result.steps[1].text, "Step 2: Go forward to mark 3 (column, estimated) at (2.00, 2.00).");
  EXPECT_EQ(result.turns[1].turn, Turn::Right);
  EXPECT_NEAR(result.turns[2].angle_deg, 0.0, 1e-9);
  const cv::Mat img = decode(result.image);
  EXPECT_EQ(pixel_at(img, result.transform.to_pixel(column.position)), bgr(column.fill_rgb));

  // An absent goal has no resolved neighbour beyond it: the scene centroid.
  r.waypoints = {"counter"};
  r.target = "hanging picture";
  const RouteResult goal = render_route(scene, r, kLimits);
  const Mark& picture = mark_named(goal.marks, "hanging picture");
  EXPECT_TRUE(picture.estimated);
  EXPECT_TRUE(picture.position.isApprox(goal.transform.to_observer(Vec2(4.0 / 3, 4.0 / 3))));
}

TEST(Route, LandmarkInstancesFormACoherentRoute) {
  // Two chairs: chair_1 lies past the goal (shortest, but the walk would
  // double back), chair_2 off to the side (a little longer, no reversal).
  const scene::Scene scene = make_scene({at("s_1", "bed", Vec2(0, 0)), at("t_1", "door", Vec2(1, 0)),
                                         at("chair_1", "chair", Vec2(1.5, 0)),
                                         at("chair_2", "chair", Vec2(0.5, 1.0)),
                                         at("chair_3", "chair", Vec2(-3, -3))});
  RouteRequest r = route_request("bed", "door", {"chairs"}, "door");
  const RouteResult result = render_route(scene, r, kLimits);
  EXPECT_EQ(result.marks[1].object_id, "chair_2");
  EXPECT_NEAR(result.route_cost, 2 * std::hypot(0.5, 1.0), 1e-9);
  EXPECT_NE(result.turns[1].turn, Turn::Back);
}

TEST(Route, ManyInstancesStayTractable) {
  // 300 chairs: the search keeps those nearest the neighbouring landmarks.
  std::vector<scene::ObjectNode> objects{at("s_1", "bed", Vec2(0, 0)), at("t_1", "door", Vec2(4, 0))};
  for (int i = 0; i < 299; ++i) objects.push_back(at("far_" + std::to_string(i), "chair", Vec2(20 + i % 20, 20 + i / 20)));
  objects.push_back(at("near_1", "chair", Vec2(2, 0.3)));
  const RouteResult result = render_route(make_scene(objects), route_request("bed", "door", {"chair", "chair"}, "door"), kLimits);
  EXPECT_EQ(result.marks[1].object_id, "near_1");
  EXPECT_EQ(result.steps.size(), 3u);
}

TEST(Route, BadInputGetsTheRightError) {
  const scene::Scene scene = square(0, true);
  using Case = BadInput<RouteRequest>;
  using R = RouteRequest;
  expect_errors<R>(square_route(), [&](const R& r) { render_route(scene, r, kLimits); },
                   {Case{"no start", [](R& r) { r.start = ""; }, ErrorKind::BadArgument, "'start'"},
                    Case{"no facing", [](R& r) { r.facing = ""; }, ErrorKind::BadArgument, "'facing'"},
                    Case{"no target", [](R& r) { r.target = ""; }, ErrorKind::BadArgument, "'target'"},
                    Case{"an empty waypoint", [](R& r) { r.waypoints = {"lamp", ""}; }, ErrorKind::BadArgument, "'waypoints[1]'"},
                    Case{"zero canvas", [](R& r) { r.width = 0; }, ErrorKind::BadArgument, "'width'"},
                    Case{"canvas over the maximum", [](R& r) { r.height = 5000; }, ErrorKind::BadArgument, "'height'"}});
  const Outcome empty = outcome([&] { render_route(make_scene({}), square_route(), kLimits); });
  EXPECT_EQ(empty.kind, ErrorKind::BadArgument) << "a scene with no objects";
  EXPECT_NE(empty.message.find("no objects"), std::string::npos) << empty.message;
}

}  // namespace
}  // namespace graft::bev
