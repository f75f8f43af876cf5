// The admin routes that change what is served (scene_registry.h):
//   PUT    /v1/scenes/{scene_id}   a scene document (JSON) or a folder format (tar)
//   DELETE /v1/scenes/{scene_id}
//   POST   /v1/scenes/{scene_id}/frames  append posed frames (JSON, or tar with their images)
//   POST   /v1/admin/reload        re-read the configured scene paths (as SIGHUP does)
// Writes take `?take_over=true` for a scene that belongs to its file and
// `If-Match: <version>` to change only the version the writer last saw.
// Each write is logged on stderr with the versions before and after.
#include <cstdio>

#include "http/http_intake.h"
#include "routes.h"

namespace graft::server {

namespace {

bool query_flag(const httplib::Request& http, const std::string& name) {
  if (!http.has_param(name)) return false;
  const std::string value = http.get_param_value(name);
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  throw Error(ErrorKind::BadArgument, "query parameter " + name + " must be true or false, got '" + value + "'",
              {{"parameter", name}});
}

WriteConditions conditions_of(const httplib::Request& http) {
  WriteConditions conditions;
  conditions.take_over = query_flag(http, "take_over");
  if (http.has_header("If-Match")) conditions.if_match = http.get_header_value("If-Match");
  return conditions;
}

// The intake let a tar body through only for a tar media type; read it as one.
bool is_archive(const httplib::Request& http) { return is_tar_media_type(http.get_header_value("Content-Type")); }

std::string log_version(const std::optional<scene::SceneVersion>& version) {
  return version ? version->text() : std::string("none");
}

// What a write answers: the new version's summary.
nlohmann::json written_json(const scene::Scene& scene, bool created) {
  return {{"id", scene.id()},
          {"created", created},
          {"owner", "api"},
          {"format", scene.source_format()},
          {"objects", scene.objects().size()},
          {"rooms", scene.rooms().size()},
          {"frames", scene.frames().size()}};
}

}  // namespace

OperationHandler handlers::put_scene(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const httplib::Request& http = call.http();
    const std::string& id = call.param("scene_id");
    if (http.body.empty()) throw Error(ErrorKind::BadArgument, "a PUT needs the scene document as its body");
    const SceneRegistry::Written written = context.registry.put(id, http.body, is_archive(http), conditions_of(http));
    const bool created = !written.previous;
    std::fprintf(stderr, "graft-server: scene '%s' %s by PUT: version %s -> %s (%zu bytes%s)\n", id.c_str(),
                 created ? "created" : "replaced", log_version(written.previous).c_str(),
                 written.scene->version().text().c_str(), http.body.size(), is_archive(http) ? ", tar" : "");
    OperationReply reply =
        OperationReply::scene_json(*written.scene, written_json(*written.scene, created), created ? 201 : 200);
    if (created) reply.headers.emplace_back("Location", "/v1/scenes/" + id);
    return reply;
  };
}

OperationHandler handlers::append_frames(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const httplib::Request& http = call.http();
    const std::string& id = call.param("scene_id");
    if (http.body.empty())
      throw Error(ErrorKind::BadArgument, "a frames upload needs {\"frames\": [...]} as its body");
    FramesUpload upload = read_frames_upload(http.body, is_archive(http), context.config.limits.scene_json);
    const size_t appended = upload.frames.size();
    const SceneRegistry::Written written = context.registry.append_frames(id, std::move(upload), conditions_of(http));
    std::fprintf(stderr, "graft-server: scene '%s' gained %zu frames: version %s -> %s (%zu bytes%s)\n", id.c_str(),
                 appended, log_version(written.previous).c_str(), written.scene->version().text().c_str(),
                 http.body.size(), is_archive(http) ? ", tar" : "");
    nlohmann::json body = written_json(*written.scene, false);
    body["appended"] = appended;
    return OperationReply::scene_json(*written.scene, std::move(body));
  };
}

OperationHandler handlers::delete_scene(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const std::string& id = call.param("scene_id");
    const scene::SceneVersion removed = context.registry.remove(id, conditions_of(call.http()));
    std::fprintf(stderr, "graft-server: scene '%s' deleted: version %s\n", id.c_str(), removed.text().c_str());
    return OperationReply::json({{"id", id}, {"deleted", true}, {"scene_version", removed.text()}});
  };
}

OperationHandler handlers::reload_scenes(const ServerContext& context) {
  return [&context](const OperationCall&) {
    const ReloadReport report = context.registry.reload();
    std::fprintf(stderr, "graft-server: reload by POST /v1/admin/reload: %s\n", report.summary().c_str());
    return OperationReply::json(report.to_json());
  };
}

}  // namespace graft::server
