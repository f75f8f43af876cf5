// GET /v1/scenes, GET /v1/scenes/{scene_id} and GET /v1/scenes/{scene_id}/graph:
// what is served (with each scene's version and owner), what failed, and each
// scene's graph in the native format (the version in its header only, so the
// document can be sent back to PUT as it is).
#include "routes.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::server {
using nlohmann::json;

namespace {

json scene_summary(const scene::Scene& scene) {
  return {{"id", scene.id()},
          {"version", scene.version().text()},
          {"format", scene.source_format()},
          {"dataset", scene.dataset()},
          {"objects", scene.objects().size()},
          {"rooms", scene.rooms().size()},
          {"frames", scene.frames().size()},
          {"perception", wire::to_json(scene.perception())}};
}

json scene_detail(const scene::Scene& scene) {
  json detail = scene_summary(scene);
  json rooms = json::array();
  for (const auto& room : scene.rooms()) {
    json entry = {{"id", room.id}, {"label", room.label}, {"floor_id", room.floor_id}};
    if (room.floor_area) entry["floor_area"] = *room.floor_area;
    rooms.push_back(std::move(entry));
  }
  // The counts the count tool answers with, so both routes always agree.
  json classes = json::array();
  for (const auto& c : tools::count(scene, std::nullopt).classes) {
    classes.push_back({{"label", c.label}, {"count", c.count}, {"instances", c.instance_ids}});
  }
  detail["rooms"] = std::move(rooms);
  detail["classes"] = std::move(classes);
  return detail;
}

}  // namespace

OperationHandler handlers::list_scenes(const ServerContext& context) {
  return [&context](const OperationCall&) {
    const auto catalog = context.registry.require_catalog();
    json scenes = json::array();
    for (const auto& [id, entry] : catalog->scenes) {
      json summary = scene_summary(*entry.scene);
      summary["owner"] = owner_name(entry.owner);
      scenes.push_back(std::move(summary));
    }
    json failed = json::array();
    for (const auto& failure : catalog->failures) failed.push_back(wire::to_json(failure));
    return OperationReply::json(
        {{"scenes", std::move(scenes)}, {"failed", std::move(failed)}, {"load_seconds", catalog->load_seconds}});
  };
}

OperationHandler handlers::describe_scene(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    return OperationReply::scene_json(*scene, scene_detail(*scene));
  };
}

// The version in the header only: the document can be sent back to PUT as it is.
OperationHandler handlers::scene_graph(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    OperationReply reply = OperationReply::json(wire::to_json(*scene));
    reply.scene_version = scene->version().text();
    return reply;
  };
}

}  // namespace graft::server
