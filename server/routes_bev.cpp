// POST /v1/scenes/{scene_id}/bev/relative-direction and .../bev/route: the
// heading-aligned bird's-eye views (core/bev). JSON with the PNG as base64,
// or the bare PNG when the client accepts image/png.
#include "bev/bev.h"
#include "common/base64.h"
#include "common/json_input.h"
#include "routes.h"

namespace graft::server {
using nlohmann::json;

namespace {

using json_input::Reader;

int canvas_side(const Reader& body, const char* field, int fallback) {
  const auto side = body.optional(field);
  return side ? static_cast<int>(side->integer(1, 1 << 30)) : fallback;
}

bev::FacingMode facing_mode(const Reader& body) {
  const auto mode = body.optional("facing_mode");
  if (!mode) return bev::FacingMode::Toward;
  const std::string name = mode->string();
  if (name == "toward") return bev::FacingMode::Toward;
  if (name == "back_to") return bev::FacingMode::BackTo;
  mode->fail("must be \"toward\" or \"back_to\"");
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
  body["image"]["base64"] = base64_encode(png);
  body["scene_id"] = scene.id;
  send_json(res, body);
}

}  // namespace

void register_bev_routes(Router& router, const ServerContext& context) {
  const bev::CanvasLimits limits{context.config.bev.max_width, context.config.bev.max_height};

  router.post("/v1/scenes/{scene_id}/bev/relative-direction",
              [&context, limits](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json json_body = req.json_object();
                const Reader body(json_body);
                body.allow_only({"standing", "facing", "target", "classes", "width", "height"});
                bev::RelativeDirectionRequest request;
                request.standing = body.field("standing").nonempty_string();
                request.facing = body.field("facing").nonempty_string();
                request.target = body.field("target").nonempty_string();
                request.classes = body.optional_nonempty_strings("classes");
                request.width = canvas_side(body, "width", context.config.bev.width);
                request.height = canvas_side(body, "height", context.config.bev.height);
                const bev::RelativeDirectionResult result = bev::render_relative_direction(*scene, request, limits);
                send_view(req, res, *scene, result.image, bev::to_json(result));
              });

  router.post("/v1/scenes/{scene_id}/bev/route",
              [&context, limits](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json json_body = req.json_object();
                const Reader body(json_body);
                body.allow_only({"start", "facing", "facing_mode", "waypoints", "target", "width", "height"});
                bev::RouteRequest request;
                request.start = body.field("start").nonempty_string();
                request.facing = body.field("facing").nonempty_string();
                request.facing_mode = facing_mode(body);
                request.waypoints = body.optional_nonempty_strings("waypoints");
                request.target = body.field("target").nonempty_string();
                request.width = canvas_side(body, "width", context.config.bev.width);
                request.height = canvas_side(body, "height", context.config.bev.height);
                const bev::RouteResult result = bev::render_route(*scene, request, limits);
                send_view(req, res, *scene, result.image, bev::to_json(result));
              });
}

}  // namespace graft::server
