#include "routes.h"

namespace graft::server {

namespace {
constexpr char kSceneVersionHeader[] = "X-Graft-Scene-Version";
}

void set_scene_version(httplib::Response& res, const scene::Scene& scene) {
  res.set_header(kSceneVersionHeader, scene.version().text());
}

void send_scene_json(httplib::Response& res, const scene::Scene& scene, nlohmann::json body, int status) {
  set_scene_version(res, scene);
  body["scene_version"] = scene.version().text();
  send_json(res, body, status);
}

}  // namespace graft::server
