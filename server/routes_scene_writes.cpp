// The admin routes that change what is served (scene_registry.h):
//   PUT    /v1/scenes/{scene_id}   a scene document (JSON) or a folder format (tar)
//   DELETE /v1/scenes/{scene_id}
//   POST   /v1/scenes/{scene_id}/frames  append posed frames (JSON, or tar with their images)
//   POST   /v1/admin/reload        re-read the configured scene paths (as SIGHUP does)
// Writes take `?take_over=true` for a scene that belongs to its file and
// `If-Match: <version>` to change only the version the writer last saw.
// Each write is logged on stderr with the versions before and after.
#include <cstdio>

#include "http_intake.h"
#include "routes.h"

namespace graft::server {

namespace {

bool query_flag(const RouteRequest& req, const std::string& name) {
  if (!req.http.has_param(name)) return false;
  const std::string value = req.http.get_param_value(name);
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  throw Error(ErrorKind::BadArgument, "query parameter " + name + " must be true or false, got '" + value + "'",
              {{"parameter", name}});
}

WriteConditions conditions_of(const RouteRequest& req) {
  WriteConditions conditions;
  conditions.take_over = query_flag(req, "take_over");
  if (req.http.has_header("If-Match")) conditions.if_match = req.http.get_header_value("If-Match");
  return conditions;
}

// The intake let a tar body through only for a tar media type; read it as one.
bool is_archive(const RouteRequest& req) { return is_tar_media_type(req.http.get_header_value("Content-Type")); }

std::string log_version(const std::optional<scene::SceneVersion>& version) {
  return version ? version->text() : std::string("none");
}

// What a write answers: the new version's summary.
nlohmann::json written_json(const scene::Scene& scene, bool created) {
  return {{"id", scene.id},
          {"created", created},
          {"owner", "api"},
          {"format", scene.source_format},
          {"objects", scene.objects.size()},
          {"rooms", scene.rooms.size()},
          {"frames", scene.frames.size()}};
}

}  // namespace

void register_scene_write_routes(Router& router, const ServerContext& context) {
  router.admin("PUT", "/v1/scenes/{scene_id}", [&context](const RouteRequest& req, httplib::Response& res) {
    const std::string& id = req.param("scene_id");
    if (req.http.body.empty()) throw Error(ErrorKind::BadArgument, "a PUT needs the scene document as its body");
    const SceneRegistry::Written written = context.registry.put(id, req.http.body, is_archive(req), conditions_of(req));
    const bool created = !written.previous;
    std::fprintf(stderr, "graft-server: scene '%s' %s by PUT: version %s -> %s (%zu bytes%s)\n", id.c_str(),
                 created ? "created" : "replaced", log_version(written.previous).c_str(),
                 written.scene->version.text().c_str(), req.http.body.size(), is_archive(req) ? ", tar" : "");
    if (created) res.set_header("Location", "/v1/scenes/" + id);
    send_scene_json(res, *written.scene, written_json(*written.scene, created), created ? 201 : 200);
  });

  router.admin("POST", "/v1/scenes/{scene_id}/frames", [&context](const RouteRequest& req, httplib::Response& res) {
    const std::string& id = req.param("scene_id");
    if (req.http.body.empty()) throw Error(ErrorKind::BadArgument, "a frames upload needs {\"frames\": [...]} as its body");
    FramesUpload upload = read_frames_upload(req.http.body, is_archive(req), context.config.limits.scene_json);
    const size_t appended = upload.frames.size();
    const SceneRegistry::Written written = context.registry.append_frames(id, std::move(upload), conditions_of(req));
    std::fprintf(stderr, "graft-server: scene '%s' gained %zu frames: version %s -> %s (%zu bytes%s)\n", id.c_str(),
                 appended, log_version(written.previous).c_str(), written.scene->version.text().c_str(),
                 req.http.body.size(), is_archive(req) ? ", tar" : "");
    nlohmann::json body = written_json(*written.scene, false);
    body["appended"] = appended;
    send_scene_json(res, *written.scene, std::move(body));
  });

  router.admin("DELETE", "/v1/scenes/{scene_id}", [&context](const RouteRequest& req, httplib::Response& res) {
    const std::string& id = req.param("scene_id");
    const scene::SceneVersion removed = context.registry.remove(id, conditions_of(req));
    std::fprintf(stderr, "graft-server: scene '%s' deleted: version %s\n", id.c_str(), removed.text().c_str());
    send_json(res, {{"id", id}, {"deleted", true}, {"scene_version", removed.text()}});
  });

  router.admin("POST", "/v1/admin/reload", [&context](const RouteRequest&, httplib::Response& res) {
    const ReloadReport report = context.registry.reload();
    std::fprintf(stderr, "graft-server: reload by POST /v1/admin/reload: %s\n", report.summary().c_str());
    send_json(res, report.to_json());
  });
}

}  // namespace graft::server
