// POST /v1/answer: a question in, one module's evidence gathered, an answer out.
// The chat completion routes share its orchestrator, and so its model gate.
#include "answer/answer.h"
#include "answer_fields.h"
#include "common/json_input.h"
#include "model_backbone.h"
#include "routes.h"
#include "wire/wire.h"

namespace graft::server {
namespace {

answer::Settings answer_settings(const Config& config) {
  answer::Settings s;
  s.ego = config.ego;
  s.bev = config.bev;
  s.budgets = config.answer;
  s.max_images = config.model.client.max_images;
  return s;
}

answer::AnswerRequest parse_answer_request(const json_input::Reader& body) {
  static const std::vector<std::string_view> known = [] {
    std::vector<std::string_view> names = {"scene_id", "question"};
    names.insert(names.end(), answer_field_names().begin(), answer_field_names().end());
    return names;
  }();
  body.allow_only(known);
  answer::AnswerRequest request;
  request.question = body.field("question").nonempty_string();
  read_answer_fields(body, request);
  return request;
}

}  // namespace

std::shared_ptr<const answer::Orchestrator> handlers::make_orchestrator(const ServerContext& context) {
  return std::make_shared<const answer::Orchestrator>(
      answer_settings(context.config),
      make_chat_backbone(context.config.model, context.config.limits.model_json, context.metrics),
      wire::model_formats());
}

OperationHandler handlers::answer(const ServerContext& context,
                                  std::shared_ptr<const answer::Orchestrator> orchestrator) {
  return [&context, orchestrator](const OperationCall& call) {
    const json_input::Reader body(call.arguments());
    answer::AnswerRequest request = parse_answer_request(body);
    request.request_id = call.request_id();
    const scene::ScenePtr scene = context.scene(body.field("scene_id").nonempty_string());
    const answer::AnswerResult result = orchestrator->answer(*scene, request);
    nlohmann::json out = wire::to_json(*scene, result, request.include_evidence);
    out["scene_id"] = scene->id();
    return OperationReply::scene_json(*scene, std::move(out));
  };
}

}  // namespace graft::server
