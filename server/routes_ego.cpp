// The egocentric module's routes (core/ego): frame metadata and images, frames
// ranked by the geometric visibility of the queried objects (paper Eq. 1-5,
// Algorithm A3), and first-appearance order. Scenes without frames are 400s.
#include <cstdio>

#include "common/json_input.h"
#include "wire/wire.h"
#include "ego/ego.h"
#include "routes.h"

namespace graft::server {
namespace {

using nlohmann::json;

using json_input::Reader;

long query_long(const httplib::Request& http, const char* name, long fallback) {
  if (!http.has_param(name)) return fallback;
  const std::string text = http.get_param_value(name);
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

OperationHandler handlers::list_frames(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    return OperationReply::scene_json(
        *scene, wire::frames_page(*scene, query_long(call.http(), "offset", 0), query_long(call.http(), "limit", 100)));
  };
}

OperationHandler handlers::frame_image(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const int index = frame_index(call.param("index"));
    try {
      ego::FrameImage image = ego::read_frame_image(*scene, index);
      return OperationReply::content(std::move(image.bytes), image.content_type, scene.get());
    } catch (const Error& e) {
      // A path that escapes the scene folder is an attack or a broken scene file: log it.
      const DetailValue* reason = e.details().find("reason");
      if (reason && reason->text() && *reason->text() == "outside_scene_folder") {
        std::fprintf(stderr, "refused frame image outside scene folder: scene %s frame %d\n", scene->id().c_str(),
                     index);
      }
      throw;
    }
  };
}

OperationHandler handlers::rank_frames(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const Reader body(call.arguments());
    body.allow_only({"classes", "object_ids", "k", "params"});
    const auto targets = ego::resolve_targets(*scene, body.optional_nonempty_strings("classes"),
                                              body.optional_nonempty_strings("object_ids"));
    const auto ranking = ego::rank_frames(*scene, targets, wire::read_ego_request_params(body, context.config.ego),
                                          context.config.answer.max_frame_scores);
    return OperationReply::scene_json(*scene, wire::to_json(*scene, ranking));
  };
}

OperationHandler handlers::appearance_order(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    const Reader body(call.arguments());
    body.allow_only({"classes", "params"});
    const auto order = ego::appearance_order(*scene, body.optional_nonempty_strings("classes"),
                                             wire::read_ego_request_params(body, context.config.ego),
                                             context.config.answer.max_frame_scores);
    return OperationReply::scene_json(*scene, wire::to_json(*scene, order));
  };
}

}  // namespace graft::server
