// POST /v1/scenes/{scene_id}/bev/relative-direction and .../bev/route: the
// heading-aligned bird's-eye views (core/bev). JSON with the PNG as base64,
// or the bare PNG when the client accepts image/png.
#include <set>

#include "bev/bev.h"
#include "mllm/wire_format.h"
#include "request_fields.h"
#include "routes.h"

namespace graft::server {
using nlohmann::json;

namespace {

int canvas_side(const json& body, const std::string& field, int fallback) {
  if (!body.contains(field)) return fallback;
  if (!body[field].is_number_integer())
    throw Error(ErrorKind::InvalidRequest, "'" + field + "' must be an integer number of pixels");
  const json& value = body[field];
  if (!value.is_number_unsigned() || value.get<unsigned long long>() > 1u << 30)
    throw Error(ErrorKind::InvalidRequest, "'" + field + "' must be a positive number of pixels, got " + value.dump());
  return value.get<int>();
}

bev::FacingMode facing_mode(const json& body) {
  if (!body.contains("facing_mode")) return bev::FacingMode::Toward;
  const json& mode = body["facing_mode"];
  if (mode == "toward") return bev::FacingMode::Toward;
  if (mode == "back_to") return bev::FacingMode::BackTo;
  throw Error(ErrorKind::InvalidRequest, "'facing_mode' must be \"toward\" or \"back_to\"");
}

bool wants_png(const RouteRequest& req) {
  return req.http.get_header_value("Accept").find("image/png") != std::string::npos;
}

void send_view(const RouteRequest& req, httplib::Response& res, const scene::Scene& scene,
               const bev::Image& image, json body) {
  const std::string png(image.png.begin(), image.png.end());
  if (wants_png(req)) {
    res.set_content(png, "image/png");
    return;
  }
  body["image"]["media_type"] = "image/png";
  body["image"]["base64"] = mllm::detail::base64_encode(png);
  body["scene_id"] = scene.id;
  send_json(res, body);
}

}  // namespace

void register_bev_routes(Router& router, const ServerContext& context) {
  const bev::CanvasLimits limits{context.config.bev.max_width, context.config.bev.max_height};

  router.post("/v1/scenes/{scene_id}/bev/relative-direction",
              [&context, limits](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json body = req.json_object();
                check_keys(body, {"standing", "facing", "target", "classes", "width", "height"});
                bev::RelativeDirectionRequest request;
                request.standing = required_string(body, "standing");
                request.facing = required_string(body, "facing");
                request.target = required_string(body, "target");
                request.classes = string_list(body, "classes");
                request.width = canvas_side(body, "width", context.config.bev.width);
                request.height = canvas_side(body, "height", context.config.bev.height);
                const bev::RelativeDirectionResult result = bev::render_relative_direction(*scene, request, limits);
                send_view(req, res, *scene, result.image, bev::to_json(result));
              });

  router.post("/v1/scenes/{scene_id}/bev/route",
              [&context, limits](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json body = req.json_object();
                check_keys(body, {"start", "facing", "facing_mode", "waypoints", "target", "width", "height"});
                bev::RouteRequest request;
                request.start = required_string(body, "start");
                request.facing = required_string(body, "facing");
                request.facing_mode = facing_mode(body);
                request.waypoints = string_list(body, "waypoints");
                request.target = required_string(body, "target");
                request.width = canvas_side(body, "width", context.config.bev.width);
                request.height = canvas_side(body, "height", context.config.bev.height);
                const bev::RouteResult result = bev::render_route(*scene, request, limits);
                send_view(req, res, *scene, result.image, bev::to_json(result));
              });
}

}  // namespace graft::server
