// POST /v1/answer: a question in, one module's evidence gathered, an answer out.
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "answer/answer.h"
#include "common/json_input.h"
#include "model_backbone.h"
#include "routes.h"

namespace graft::server {
namespace {

answer::Settings answer_settings(const Config& config) {
  answer::Settings s;
  s.ego = config.ego;
  s.bev_width = config.bev.width;
  s.bev_height = config.bev.height;
  s.bev_max_width = config.bev.max_width;
  s.bev_max_height = config.bev.max_height;
  s.max_images = config.model.max_images;
  return s;
}

// The configured model server, or none when no base_url is set. A key variable
// that is unset or empty (compose's `${KEY:-}`) means no Authorization header:
// local servers need none.
std::shared_ptr<const answer::Backbone> model_backbone(const ModelSettings& model,
                                                       const json_input::Limits& reply_limits) {
  if (model.base_url.empty()) return nullptr;
  mllm::ClientConfig c;
  c.base_url = model.base_url;
  c.model = model.model;
  c.api_key_env = model.api_key_env;
  const char* key = c.api_key_env.empty() ? nullptr : std::getenv(c.api_key_env.c_str());
  if (!c.api_key_env.empty() && (key == nullptr || *key == '\0')) {
    std::fprintf(stderr, "graft-server: %s is not set or empty; calling %s without an API key\n",
                 c.api_key_env.c_str(), c.base_url.c_str());
    c.api_key_env.clear();
  }
  c.deadline_ms = static_cast<long>(model.timeout_s * 1000);
  c.request_timeout_ms = c.deadline_ms;
  c.max_retries = model.retries;
  c.max_images = model.max_images;
  c.reply_limits = reply_limits;
  return std::make_shared<ChatBackbone>(c, std::make_shared<ModelGate>(model.max_concurrent, model.max_queue));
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
      answer_settings(context.config), model_backbone(context.config.model, context.config.limits.model_json));
  router.post("/v1/answer", [&context, orchestrator](const RouteRequest& req, httplib::Response& res) {
    const nlohmann::json json_body = req.json_object();
    const json_input::Reader body(json_body);
    const answer::AnswerRequest request = parse_answer_request(body);
    const scene::ScenePtr scene = context.scene(body.field("scene_id").nonempty_string());
    const answer::AnswerResult result = orchestrator->answer(*scene, request);
    nlohmann::json out = result.to_json(request.include_evidence);
    out["scene_id"] = scene->id;
    send_json(res, out);
  });
}

}  // namespace graft::server
