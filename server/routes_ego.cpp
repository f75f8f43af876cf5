// The egocentric module's routes (core/ego): frame metadata and images, frames
// ranked by the geometric visibility of the queried objects (paper Eq. 1-5,
// Algorithm A3), and first-appearance order. Scenes without frames are 400s.
#include <cstdio>

#include "common/json_input.h"
#include "ego/ego.h"
#include "routes.h"
#include "wire/wire.h"

namespace graft::server {
namespace {

using nlohmann::json;

using json_input::Reader;

long query_long(const RouteRequest& req, const char* name, long fallback) {
  if (!req.http.has_param(name)) return fallback;
  const std::string text = req.http.get_param_value(name);
  try {
    size_t used = 0;
    const long value = std::stol(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw Error(ErrorKind::BadArgument, std::string("query parameter '") + name + "' must be an integer",
              {{"parameter", name}});
}

int frame_index(const std::string& text) {
  try {
    size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size()) return value;
  } catch (const std::exception&) {
  }
  throw Error(ErrorKind::BadArgument, "frame index '" + text + "' must be an integer", {{"parameter", "index"}});
}

}  // namespace

void register_ego_routes(Router& router, const ServerContext& context) {
  router.get("/v1/scenes/{scene_id}/frames", [&context](const RouteRequest& req, httplib::Response& res) {
    const scene::ScenePtr scene = context.scene(req.param("scene_id"));
    send_scene_json(res, *scene, wire::frames_page(*scene, query_long(req, "offset", 0), query_long(req, "limit", 100)));
  });

  router.get("/v1/scenes/{scene_id}/frames/{index}/image",
             [&context](const RouteRequest& req, httplib::Response& res) {
               const scene::ScenePtr scene = context.scene(req.param("scene_id"));
               const int index = frame_index(req.param("index"));
               try {
                 const ego::FrameImage image = ego::read_frame_image(*scene, index);
                 set_scene_version(res, *scene);
                 res.set_content(image.bytes, image.content_type.c_str());
               } catch (const Error& e) {
                 // A path that escapes the scene folder is an attack or a broken scene file: log it.
                 if (e.details().is_object() && e.details().value("reason", "") == "outside_scene_folder") {
                   std::fprintf(stderr, "refused frame image outside scene folder: scene %s frame %d\n",
                                scene->id.c_str(), index);
                 }
                 throw;
               }
             });

  router.post("/v1/scenes/{scene_id}/frames/rank", [&context](const RouteRequest& req, httplib::Response& res) {
    const scene::ScenePtr scene = context.scene(req.param("scene_id"));
    const json json_body = req.json_object();
    const Reader body(json_body);
    body.allow_only({"classes", "object_ids", "k", "params"});
    const auto targets = ego::resolve_targets(*scene, body.optional_nonempty_strings("classes"),
                                              body.optional_nonempty_strings("object_ids"));
    const auto ranking = ego::rank_frames(*scene, targets, wire::read_ego_request_params(body, context.config.ego),
                                          context.config.answer.max_frame_scores);
    send_scene_json(res, *scene, wire::to_json(*scene, ranking));
  });

  router.post("/v1/scenes/{scene_id}/appearance-order",
              [&context](const RouteRequest& req, httplib::Response& res) {
                const scene::ScenePtr scene = context.scene(req.param("scene_id"));
                const json json_body = req.json_object();
                const Reader body(json_body);
                body.allow_only({"classes", "params"});
                const auto order = ego::appearance_order(*scene, body.optional_nonempty_strings("classes"),
                                                         wire::read_ego_request_params(body, context.config.ego),
                                                         context.config.answer.max_frame_scores);
                send_scene_json(res, *scene, wire::to_json(*scene, order));
              });
}

}  // namespace graft::server
