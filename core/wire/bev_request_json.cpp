// Reading BEV requests from JSON: one place for the HTTP routes and the
// orchestrator, so both accept and refuse the same bodies; and the module's
// settings from the server config.
#include "wire/wire.h"

namespace graft::wire {
namespace {

using json_input::Reader;

// Wide enough for any int the canvas check then bounds by the configuration.
int canvas_side(const Reader& body, const char* field, int fallback) {
  const auto side = body.optional(field);
  return side ? static_cast<int>(side->integer(1, 1 << 30)) : fallback;
}

bev::FacingMode read_facing_mode(const Reader& body) {
  const auto mode = body.optional("facing_mode");
  if (!mode) return bev::FacingMode::Toward;
  const std::string name = mode->string();
  if (name == "toward") return bev::FacingMode::Toward;
  if (name == "back_to") return bev::FacingMode::BackTo;
  mode->fail("must be \"toward\" or \"back_to\"");
}

}  // namespace

bev::RelativeDirectionRequest read_relative_direction_request(const Reader& body, const bev::CanvasSize& canvas) {
  body.allow_only({"standing", "facing", "target", "classes", "width", "height"});
  bev::RelativeDirectionRequest request;
  request.standing = body.field("standing").nonempty_string();
  request.facing = body.field("facing").nonempty_string();
  request.target = body.field("target").nonempty_string();
  request.classes = body.optional_nonempty_strings("classes");
  request.width = canvas_side(body, "width", canvas.width);
  request.height = canvas_side(body, "height", canvas.height);
  return request;
}

bev::RouteRequest read_route_request(const Reader& body, const bev::CanvasSize& canvas) {
  body.allow_only({"start", "facing", "facing_mode", "waypoints", "target", "width", "height"});
  bev::RouteRequest request;
  request.start = body.field("start").nonempty_string();
  request.facing = body.field("facing").nonempty_string();
  request.facing_mode = read_facing_mode(body);
  request.waypoints = body.optional_nonempty_strings("waypoints");
  request.target = body.field("target").nonempty_string();
  request.width = canvas_side(body, "width", canvas.width);
  request.height = canvas_side(body, "height", canvas.height);
  return request;
}

bev::Settings read_bev_settings(const Reader& section) {
  section.allow_only({"width", "height", "max_width", "max_height"});
  bev::Settings settings;
  settings.limits.max_width = static_cast<int>(section.field("max_width").integer(1, 16384));
  settings.limits.max_height = static_cast<int>(section.field("max_height").integer(1, 16384));
  settings.canvas.width = static_cast<int>(section.field("width").integer(1, settings.limits.max_width));
  settings.canvas.height = static_cast<int>(section.field("height").integer(1, settings.limits.max_height));
  return settings;
}

nlohmann::json to_json(const bev::Settings& settings) {
  return {{"width", settings.canvas.width}, {"height", settings.canvas.height},
          {"max_width", settings.limits.max_width}, {"max_height", settings.limits.max_height}};
}

}  // namespace graft::wire
