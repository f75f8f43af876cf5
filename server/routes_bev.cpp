// POST /v1/scenes/{scene_id}/bev/relative-direction and .../bev/route: the
// heading-aligned bird's-eye views (core/bev). JSON with the PNG as base64,
// or the bare PNG when the client accepts image/png.
#include "bev/bev.h"
#include "wire/wire.h"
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
  body["scene_id"] = scene.id();
  return OperationReply::scene_json(scene, std::move(body));
}

// A view's handler: the arguments read by `read`, drawn by `render`.
template <typename Read, typename Render>
OperationHandler view_handler(const ServerContext& context, Read read, Render render) {
  return [&context, read, render, limits = context.config.bev.limits, canvas = context.config.bev.canvas](
             const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const auto request = read(Reader(call.arguments()), canvas);
    const auto result = render(*scene, request, limits);
    return view_reply(call, *scene, result.image, wire::to_json(result));
  };
}

}  // namespace

OperationHandler handlers::bev_relative_direction(const ServerContext& context) {
  return view_handler(context, &wire::read_relative_direction_request, &bev::render_relative_direction);
}

OperationHandler handlers::bev_route(const ServerContext& context) {
  return view_handler(context, &wire::read_route_request, &bev::render_route);
}

}  // namespace graft::server
