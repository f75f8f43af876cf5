// Reading BEV requests from JSON: one place for the HTTP routes and the
// orchestrator, so both accept and refuse the same bodies.
#include "bev/bev.h"

namespace graft::bev {
namespace {

using json_input::Reader;

// Wide enough for any int the canvas check then bounds by the configuration.
int canvas_side(const Reader& body, const char* field, int fallback) {
  const auto side = body.optional(field);
  return side ? static_cast<int>(side->integer(1, 1 << 30)) : fallback;
}

FacingMode read_facing_mode(const Reader& body) {
  const auto mode = body.optional("facing_mode");
  if (!mode) return FacingMode::Toward;
  const std::string name = mode->string();
  if (name == "toward") return FacingMode::Toward;
  if (name == "back_to") return FacingMode::BackTo;
  mode->fail("must be \"toward\" or \"back_to\"");
}

}  // namespace

RelativeDirectionRequest RelativeDirectionRequest::from_json(const Reader& body, const CanvasSize& canvas) {
  body.allow_only({"standing", "facing", "target", "classes", "width", "height"});
  RelativeDirectionRequest request;
  request.standing = body.field("standing").nonempty_string();
  request.facing = body.field("facing").nonempty_string();
  request.target = body.field("target").nonempty_string();
  request.classes = body.optional_nonempty_strings("classes");
  request.width = canvas_side(body, "width", canvas.width);
  request.height = canvas_side(body, "height", canvas.height);
  return request;
}

RouteRequest RouteRequest::from_json(const Reader& body, const CanvasSize& canvas) {
  body.allow_only({"start", "facing", "facing_mode", "waypoints", "target", "width", "height"});
  RouteRequest request;
  request.start = body.field("start").nonempty_string();
  request.facing = body.field("facing").nonempty_string();
  request.facing_mode = read_facing_mode(body);
  request.waypoints = body.optional_nonempty_strings("waypoints");
  request.target = body.field("target").nonempty_string();
  request.width = canvas_side(body, "width", canvas.width);
  request.height = canvas_side(body, "height", canvas.height);
  return request;
}

}  // namespace graft::bev
