// POST /v1/scenes/{scene_id}/bev/relative-direction and .../bev/route: the
// heading-aligned bird's-eye views (core/bev). JSON with the PNG as base64,
// or the bare PNG when the client accepts image/png.
#include "bev/bev.h"
#include "common/base64.h"
#include "common/json_input.h"
#include "routes.h"
#include "wire/wire.h"

namespace graft::server {
using nlohmann::json;

namespace {

using json_input::Reader;

bool wants_png(const RouteRequest& req) {
  return req.http.get_header_value("Accept").find("image/png") != std::string::npos;
}

void send_view(const RouteRequest& req, httplib::Response& res, const scene::Scene& scene,
               const bev::Image& image, json body) {
  const std::string png(image.png.begin(), image.png.end());
  if (wants_png(req)) {
    set_scene_version(res, scene);
    res.set_content(png, "image/png");
    return;
  }
  body["image"]["media_type"] = "image/png";
  body["image"]["base64"] = base64_encode(png);
  body["scene_id"] = scene.id;
  send_scene_json(res, scene, std::move(body));
}

}  // namespace

void register_bev_routes(Router& router, const ServerContext& context) {
  const bev::CanvasLimits limits = context.config.bev.limits;
  const bev::CanvasSize canvas = context.config.bev.canvas;

  router.post("/v1/scenes/{scene_id}/bev/relative-direction",
              [&context, limits, canvas](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json json_body = req.json_object();
                const auto request = wire::read_relative_direction_request(Reader(json_body), canvas);
                const bev::RelativeDirectionResult result = bev::render_relative_direction(*scene, request, limits);
                send_view(req, res, *scene, result.image, wire::to_json(result));
              });

  router.post("/v1/scenes/{scene_id}/bev/route",
              [&context, limits, canvas](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json json_body = req.json_object();
                const auto request = wire::read_route_request(Reader(json_body), canvas);
                const bev::RouteResult result = bev::render_route(*scene, request, limits);
                send_view(req, res, *scene, result.image, wire::to_json(result));
              });
}

}  // namespace graft::server
