// Algorithm A2: the BEV for route planning, its numbered marks and step list,
// and the signed turn at every decision point.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "bev/bev.h"
#include "bev/detail/canvas.h"
#include "bev/detail/landmarks.h"

namespace graft::bev {
namespace {

constexpr double kHorizontalNormalMin = 1e-3;  // below this a normal is vertical: no heading
constexpr double kCoincidentM = 1e-6;

const char* kRouteInstruction =
    "You are a robot. This is a top-down (bird's-eye) view of the room, drawn with you at the "
    "anchor. It is aligned to your heading, so your INITIAL facing direction points UP: the top "
    "of the image is FRONT, the bottom is BACK, the left is LEFT and the right is RIGHT "
    "(+y = forward, -y = back, +x = right, -x = left).\n"
    "After each \"go forward to X\" you face the direction you just walked, while the image "
    "stays fixed in this initial frame.\n";
const char* kRouteJudgement =
    "Judge each turn from the image: see where the next mark lies relative to your current "
    "facing, and choose the matching turn.\n";

// One point of the route (start, waypoints, target), resolved or estimated.
struct RoutePoint {
  std::string asked;
  const scene::ObjectNode* object = nullptr;  // null when estimated
  Vec2 world = Vec2::Zero();
  std::string estimate_note;
};

Vec2 centroid_of_objects(const scene::Scene& scene) {
  Vec2 sum = Vec2::Zero();
  for (const scene::ObjectNode& o : scene.objects()) sum += o.box.center.head<2>();
  return sum / static_cast<double>(scene.objects().size());
}

void require_name(const std::string& name, const std::string& field) {
  if (name.empty()) throw Error(ErrorKind::BadArgument, "'" + field + "' is required: a route needs it");
}

// Landmarks present in the graph get the instance combination that makes the
// route coherent (landmarks.h). An absent landmark between resolved ones is
// spaced evenly on the straight line joining them (it was walked past on the
// way); one at either end, with no resolved neighbour beyond it, is placed at
// the centroid of the scene's objects, the least-committal floor position.
std::vector<RoutePoint> resolve_route(const scene::Scene& scene, const std::vector<std::string>& names,
                                      double& cost) {
  std::vector<RoutePoint> points(names.size());
  std::vector<std::vector<const scene::ObjectNode*>> present;
  std::vector<size_t> present_at;
  for (size_t i = 0; i < names.size(); ++i) {
    points[i].asked = names[i];
    auto candidates = detail::landmark_candidates(scene, names[i]);
    if (candidates.empty()) continue;
    present.push_back(std::move(candidates));
    present_at.push_back(i);
  }
  const detail::RouteChoice choice = detail::choose_route_instances(present);
  cost = choice.cost;
  for (size_t k = 0; k < present_at.size(); ++k) {
    points[present_at[k]].object = choice.chosen[k];
    points[present_at[k]].world = choice.chosen[k]->box.center.head<2>();
  }

  const Vec2 centroid = centroid_of_objects(scene);
  for (size_t i = 0; i < points.size(); ++i) {
    if (points[i].object) continue;
    size_t before = i, after = i;
    while (before > 0 && !points[before].object) --before;
    while (after + 1 < points.size() && !points[after].object) ++after;
    if (points[before].object && points[after].object) {
      const double t = double(i - before) / double(after - before);
      points[i].world = (1 - t) * points[before].world + t * points[after].world;
      points[i].estimate_note = "'" + names[i] + "' is not in the scene graph: placed on the line from " +
                                scene.instance_label(*points[before].object) + " to " +
                                scene.instance_label(*points[after].object);
    } else {
      points[i].world = centroid;
      points[i].estimate_note =
          "'" + names[i] + "' is not in the scene graph: placed at the centroid of the scene's objects";
    }
  }
  return points;
}

// The initial heading (world xy) and where it came from (paper, appendix A2).
std::pair<Vec2, HeadingSource> initial_heading(const scene::Scene& scene, const RouteRequest& request,
                                               const RoutePoint& start, RoutePoint& facing) {
  const auto start_candidates = detail::landmark_candidates(scene, request.start);
  auto facing_candidates = detail::landmark_candidates(scene, request.facing);
  const bool same_name =
      start_candidates.empty() && facing_candidates.empty()
          ? scene::ClassVocabulary::fold_spelling(request.start) ==
                scene::ClassVocabulary::fold_spelling(request.facing)
          : start_candidates == facing_candidates;

  if (!same_name) {
    if (facing_candidates.empty()) {
      facing.world = centroid_of_objects(scene);
      facing.estimate_note = "'" + request.facing +
                             "' is not in the scene graph: placed at the centroid of the scene's objects";
    } else {  // of several instances, the one nearest the start is the one faced
      facing.object = *std::min_element(
          facing_candidates.begin(), facing_candidates.end(), [&](auto* a, auto* b) {
            return (a->box.center.template head<2>() - start.world).norm() <
                   (b->box.center.template head<2>() - start.world).norm();
          });
      facing.world = facing.object->box.center.head<2>();
    }
    if ((facing.world - start.world).norm() > kCoincidentM)
      return {facing.world - start.world, HeadingSource::StartToFacing};
  }
  // Start and facing are the same object: face it, i.e. look against its
  // outward surface normal.
  if (start.object) {
    const Vec2 normal = start.object->normal.head<2>();
    if (normal.norm() > kHorizontalNormalMin) return {-normal, HeadingSource::StartNormal};
  }
  // No horizontal normal: objects face into the room, so look from the
  // scene's centroid through the start.
  const Vec2 away = start.world - centroid_of_objects(scene);
  if (away.norm() > kCoincidentM) return {away, HeadingSource::AwayFromSceneCentroid};
  return {Vec2(0, 1), HeadingSource::WorldY};
}

std::string coordinates(const Vec2& p) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.2f, %.2f)", std::fabs(p.x()) < 5e-3 ? 0.0 : p.x(),
                std::fabs(p.y()) < 5e-3 ? 0.0 : p.y());
  return text;
}

}  // namespace

std::string heading_source_name(HeadingSource source, bool reversed) {
  const char* name = source == HeadingSource::StartToFacing           ? "start_to_facing"
                     : source == HeadingSource::StartNormal           ? "start_normal"
                     : source == HeadingSource::AwayFromSceneCentroid ? "away_from_scene_centroid"
                                                                      : "world_y";
  return std::string(name) + (reversed ? "_reversed" : "");
}

Turn classify_turn(double signed_angle_deg) {
  if (std::fabs(signed_angle_deg) >= kTurnBackDeg) return Turn::Back;
  return signed_angle_deg > 0 ? Turn::Left : Turn::Right;
}

RouteResult render_route(const scene::Scene& scene, const RouteRequest& request, const CanvasLimits& limits) {
  detail::check_canvas(request.width, request.height, limits);
  require_name(request.start, "start");
  require_name(request.facing, "facing");
  require_name(request.target, "target");
  for (size_t i = 0; i < request.waypoints.size(); ++i)
    require_name(request.waypoints[i], "waypoints[" + std::to_string(i) + "]");
  if (scene.objects().empty())
    throw Error(ErrorKind::BadArgument, "scene '" + scene.id() + "' has no objects to route between");

  std::vector<std::string> names{request.start};
  names.insert(names.end(), request.waypoints.begin(), request.waypoints.end());
  names.push_back(request.target);
  RouteResult result;
  const std::vector<RoutePoint> route = resolve_route(scene, names, result.route_cost);
  RoutePoint facing;
  facing.asked = request.facing;
  auto [heading, source] = initial_heading(scene, request, route.front(), facing);
  const bool facing_distinct = source == HeadingSource::StartToFacing;
  if (request.facing_mode == FacingMode::BackTo) heading = -heading;
  result.heading_source = source;
  result.heading_reversed = request.facing_mode == FacingMode::BackTo;
  result.transform = detail::heading_up(route.front().world, heading);

  // Marks: route points in visiting order (an instance visited twice keeps
  // its mark), then the facing landmark, then every other object.
  std::map<const scene::ObjectNode*, int> mark_of;
  std::vector<int> route_marks;
  auto add_mark = [&](const RoutePoint& p) {
    if (p.object && mark_of.count(p.object)) return mark_of[p.object];
    Mark m;
    m.number = static_cast<int>(result.marks.size()) + 1;
    m.name = p.object ? scene.instance_label(*p.object) : p.asked;
    m.object_id = p.object ? p.object->id : "";
    m.position = result.transform.to_observer(p.world);
    m.fill_rgb = detail::fill_colour(m.number - 1);
    m.estimated = p.object == nullptr;
    m.estimate_note = p.estimate_note;
    if (p.object) mark_of[p.object] = m.number;
    result.marks.push_back(m);
    return m.number;
  };
  for (const RoutePoint& p : route) route_marks.push_back(add_mark(p));
  if (facing_distinct) add_mark(facing);
  for (const scene::ObjectNode& o : scene.objects()) add_mark({"", &o, o.box.center.head<2>(), ""});

  // Legs in the initial observer frame; the turn before each leg.
  Vec2 direction(0, 1);  // the initial heading
  for (size_t k = 1; k < route.size(); ++k) {
    const Mark& from = result.marks[route_marks[k - 1] - 1];
    const Mark& to = result.marks[route_marks[k] - 1];
    const Vec2 leg = to.position - from.position;
    const double angle = leg.norm() < kCoincidentM ? 0.0 : detail::signed_turn_deg(direction, leg);
    result.turns.push_back({from.number, from.name, angle, classify_turn(angle)});
    if (leg.norm() >= kCoincidentM) direction = leg;

    RouteLeg step;
    step.step = static_cast<int>(k);
    step.mark = to.number;
    step.name = to.name;
    step.position = to.position;
    step.estimated = to.estimated;
    step.text = "Step " + std::to_string(k) + ": Go forward to mark " + std::to_string(to.number) + " (" +
                to.name + (to.estimated ? ", estimated" : "") + ") at " + coordinates(to.position) + ".";
    result.steps.push_back(std::move(step));
  }

  detail::View view;
  view.legend = "UP = INITIAL FACING (+y)   RIGHT = +x";
  for (const Mark& m : result.marks) {
    const scene::ObjectNode* o = m.estimated ? nullptr : scene.find_object(m.object_id);
    view.shapes.push_back({o ? detail::observer_footprint(o->box, result.transform)
                             : detail::estimate_marker(m.position),
                           std::to_string(m.number),
                           std::to_string(m.number) + " " + m.name + (m.estimated ? " (est.)" : ""),
                           m.fill_rgb});
  }
  detail::fit(view, request.width, request.height, result.transform);
  detail::Drawing drawing = detail::draw(view, result.transform, request.width, request.height);
  result.image = std::move(drawing.image);
  for (size_t i = 0; i < result.marks.size(); ++i) result.marks[i].layout = std::move(drawing.layout[i]);

  std::string marks_line = "Object marks: ";
  for (size_t k = 0; k < route.size(); ++k) {
    const Mark& m = result.marks[route_marks[k] - 1];
    marks_line += (k ? ", " : "") + std::to_string(m.number) + "=" + m.name +
                  (k == 0 ? " (anchor)" : k + 1 == route.size() ? " (target)" : "") +
                  (m.estimated ? " (estimated position)" : "");
  }
  // The names the image had no room for, so every drawn number can be read.
  std::string unnamed;
  for (const Mark& m : result.marks) {
    const bool on_route = std::find(route_marks.begin(), route_marks.end(), m.number) != route_marks.end();
    if (!on_route && m.layout.label == std::to_string(m.number))
      unnamed += (unnamed.empty() ? "Marks drawn by number only: " : ", ") + std::to_string(m.number) + "=" + m.name;
  }
  if (!unnamed.empty()) marks_line += "\n" + unnamed;
  std::string steps = "Route:\n";
  for (size_t k = 0; k < result.steps.size(); ++k) {
    if (k > 0) steps += "  [turn left / turn right / turn back]\n";
    steps += "  " + result.steps[k].text + "\n";
  }
  result.prompt = kRouteInstruction + marks_line + "\n" + steps + kRouteJudgement;
  return result;
}

}  // namespace graft::bev
