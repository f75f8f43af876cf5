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

OperationReply view_reply(const OperationCall& call, const scene::Scene& scene, const bev::Image& image, json body) {
  std::string png(image.png.begin(), image.png.end());
  if (call.accepts("image/png")) return OperationReply::content(std::move(png), "image/png", &scene);
  body["image"]["media_type"] = "image/png";
  body["image"]["base64"] = base64_encode(png);
  body["scene_id"] = scene.id;
  return OperationReply::scene_json(scene, std::move(body));
}

}  // namespace

OperationHandler handlers::bev_relative_direction(const ServerContext& context) {
  return [&context, limits = context.config.bev.limits, canvas = context.config.bev.canvas](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const auto request = bev::RelativeDirectionRequest::from_json(Reader(call.arguments()), canvas);
    const bev::RelativeDirectionResult result = bev::render_relative_direction(*scene, request, limits);
    return view_reply(call, *scene, result.image, bev::to_json(result));
  };
}

OperationHandler handlers::bev_route(const ServerContext& context) {
  return [&context, limits = context.config.bev.limits, canvas = context.config.bev.canvas](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const auto request = bev::RouteRequest::from_json(Reader(call.arguments()), canvas);
    const bev::RouteResult result = bev::render_route(*scene, request, limits);
    return view_reply(call, *scene, result.image, bev::to_json(result));
  };
}

}  // namespace graft::server
