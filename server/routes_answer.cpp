// POST /v1/answer: a question in, one module's evidence gathered, an answer out.
#include <limits>

#include "answer/answer.h"
#include "common/json_input.h"
#include "model_backbone.h"
#include "request_id.h"
#include "routes.h"

namespace graft::server {
namespace {

answer::Settings answer_settings(const Config& config) {
  answer::Settings s;
  s.ego = config.ego;
  s.bev = config.bev;
  s.budgets = config.answer;
  s.max_images = config.model.max_images;
  return s;
}

answer::AnswerRequest parse_answer_request(const json_input::Reader& body) {
  body.allow_only({"scene_id", "question", "options", "backbone", "routing", "method", "k", "include_evidence"});
  answer::AnswerRequest request;
  request.question = body.field("question").nonempty_string();
  if (const auto v = body.optional("backbone")) request.backbone = v->nonempty_string();
  if (const auto v = body.optional("routing")) request.routing = v->nonempty_string();
  if (const auto v = body.optional("method")) request.method = v->nonempty_string();
  request.options = body.optional_nonempty_strings("options");
  // The orchestrator checks k against its own bound; here it only must fit an int.
  if (const auto v = body.optional("k"))
    request.k = static_cast<int>(v->integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  if (const auto v = body.optional("include_evidence")) request.include_evidence = v->boolean();
  return request;
}

}  // namespace

void register_answer_routes(Router& router, const ServerContext& context) {
  auto orchestrator = std::make_shared<const answer::Orchestrator>(
      answer_settings(context.config), make_chat_backbone(context.config.model, context.config.limits.model_json, context.metrics));
  router.post("/v1/answer", [&context, orchestrator](const RouteRequest& req, httplib::Response& res) {
    const nlohmann::json json_body = req.json_object();
    const json_input::Reader body(json_body);
    answer::AnswerRequest request = parse_answer_request(body);
    request.request_id = req.http.get_header_value(request_id::kHeader);  // set by the front door
    const scene::ScenePtr scene = context.scene(body.field("scene_id").nonempty_string());
    const answer::AnswerResult result = orchestrator->answer(*scene, request);
    nlohmann::json out = result.to_json(request.include_evidence);
    out["scene_id"] = scene->id;
    send_scene_json(res, *scene, std::move(out));
  });
}

}  // namespace graft::server
