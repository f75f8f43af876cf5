// Algorithm A1: the heading-aligned BEV for relative direction, its textual
// key, and the VSI-Bench reading of the same geometry.
#include <algorithm>
#include <cmath>
#include <set>

#include "bev/bev.h"
#include "bev/detail/canvas.h"
#include "bev/detail/landmarks.h"

namespace graft::bev {
namespace {

constexpr double kCoincidentM = 1e-6;

const char* kRelativeDirectionInstruction =
    "This is a top-down (bird's-eye) view of the room, drawn with you at the anchor object. "
    "It is aligned to your heading: your facing direction points UP, so the top of the image is "
    "FRONT, the bottom is BACK, the left is LEFT and the right is RIGHT. A dashed dark-blue arrow "
    "runs from where you stand to the TARGET named in the question. Decide which quadrant the "
    "arrow points into and map it onto the listed options; never choose a direction that is not "
    "among them.\n"
    "Object positions in your observer frame (+x = right, +y = forward, metres):\n";

std::string key_text(const std::vector<Mark>& key) {
  std::string text;
  for (const Mark& m : key)
    text += "    " + std::to_string(m.number) + " " + m.name + ": [" +
            detail::signed_fixed(m.position.x(), 1) + ", " + detail::signed_fixed(m.position.y(), 1) +
            "]\n";
  return text;
}

// Standing, facing and target first (marks 1-3), then the requested classes'
// instances in scene order; only the roles when none is given (the paper's
// selective view), every object for kEveryClass.
std::vector<const scene::ObjectNode*> drawn_objects(const scene::Scene& scene,
                                                    const RelativeDirectionRequest& request,
                                                    const std::vector<const scene::ObjectNode*>& roles) {
  std::set<const scene::ObjectNode*> wanted(roles.begin(), roles.end());
  for (const std::string& name : request.classes) {
    if (name == kEveryClass) {
      for (const scene::ObjectNode& o : scene.objects()) wanted.insert(&o);
    } else {  // looked up even beside kEveryClass, so an unknown class is still a 404
      for (const scene::ObjectNode* o : scene.instances_of(name)) wanted.insert(o);
    }
  }
  std::vector<const scene::ObjectNode*> drawn;
  for (const scene::ObjectNode* o : roles)
    if (std::find(drawn.begin(), drawn.end(), o) == drawn.end()) drawn.push_back(o);
  for (const scene::ObjectNode& o : scene.objects())
    if (wanted.count(&o) && std::find(drawn.begin(), drawn.end(), &o) == drawn.end())
      drawn.push_back(&o);
  return drawn;
}

}  // namespace

double relative_direction_angle(const Vec2& standing, const Vec2& facing, const Vec2& target) {
  const Vec2 forward = facing - standing, to_target = target - standing;
  if (forward.norm() < kCoincidentM)
    throw Error(ErrorKind::BadArgument,
                "'facing' lies at the standing position on the floor plane: there is no facing direction");
  if (to_target.norm() < kCoincidentM)
    throw Error(ErrorKind::BadArgument,
                "'target' lies at the standing position on the floor plane: it has no direction");
  const double radians = std::atan2(to_target.y(), to_target.x()) - std::atan2(forward.y(), forward.x());
  double degrees = std::fmod(radians * 180.0 / M_PI + 720.0, 360.0);
  if (degrees >= 360.0) degrees = 0.0;
  return degrees;
}

RelativeDirectionReading read_relative_direction(double angle_deg) {
  RelativeDirectionReading r;
  r.angle_deg = angle_deg;
  r.hard = angle_deg < 90    ? "front-left"
           : angle_deg < 180 ? "back-left"
           : angle_deg < 270 ? "back-right"
                             : "front-right";
  r.medium = angle_deg < 135 ? "left" : angle_deg < 225 ? "back" : "right";
  r.easy = angle_deg < 180 ? "left" : "right";
  return r;
}

RelativeDirectionResult render_relative_direction(const scene::Scene& scene,
                                                  const RelativeDirectionRequest& request,
                                                  const CanvasLimits& limits) {
  detail::check_canvas(request.width, request.height, limits);
  const scene::ObjectNode& standing = detail::resolve_single(scene, "standing", request.standing);
  const scene::ObjectNode& facing = detail::resolve_single(scene, "facing", request.facing);
  const scene::ObjectNode& target = detail::resolve_single(scene, "target", request.target);
  if (&standing == &facing)
    throw Error(ErrorKind::BadArgument, "'standing' and 'facing' are the same object ('" +
                                               standing.id + "'): there is no facing direction");

  const Vec2 a = standing.box.center.head<2>(), f = facing.box.center.head<2>();
  RelativeDirectionResult result;
  result.reading = read_relative_direction(relative_direction_angle(a, f, target.box.center.head<2>()));
  result.standing_id = standing.id;
  result.facing_id = facing.id;
  result.target_id = target.id;
  result.transform = detail::heading_up(a, f - a);

  detail::View view;
  view.legend = "UP = FRONT (+y)   RIGHT = +x";
  const auto drawn = drawn_objects(scene, request, {&standing, &facing, &target});
  for (size_t i = 0; i < drawn.size(); ++i) {
    Mark m;
    m.number = static_cast<int>(i) + 1;
    m.name = scene.instance_label(*drawn[i]);
    m.object_id = drawn[i]->id;
    m.position = result.transform.to_observer(drawn[i]->box.center.head<2>());
    m.fill_rgb = detail::fill_colour(static_cast<int>(i));
    view.shapes.push_back({detail::observer_footprint(drawn[i]->box, result.transform),
                           std::to_string(m.number), std::to_string(m.number) + " " + m.name, m.fill_rgb});
    result.key.push_back(std::move(m));
  }
  view.arrow = std::make_pair(Vec2(0, 0), result.transform.to_observer(target.box.center.head<2>()));
  detail::fit(view, request.width, request.height, result.transform);
  detail::Drawing drawing = detail::draw(view, result.transform, request.width, request.height);
  result.image = std::move(drawing.image);
  for (size_t i = 0; i < result.key.size(); ++i) result.key[i].layout = std::move(drawing.layout[i]);
  result.prompt = kRelativeDirectionInstruction + key_text(result.key);
  return result;
}

}  // namespace graft::bev
