// The OpenAI-compatible front door: POST /v1/chat/completions and
// GET /v1/models, so an OpenAI SDK or a chat UI can ask GraFT questions.
//
// Each scene is a model named "graft/<scene_id>". The last user message is
// the question (earlier turns are not read: every question is answered on
// its own, from the scene's evidence); the `graft` member takes the fields
// /v1/answer takes besides scene_id and question. The reply is a chat
// completion whose content is the answer text, with /v1/answer's reply in
// its `graft` member. The front door checks keys and hosts as for every
// route, and errors keep the one error shape, which is OpenAI's.
//
// `stream: true` gets the same answer as server-sent chunks. The answer is
// made whole first (a model's reply is normalised to an option letter or a
// number only once it is complete), so the content arrives as one delta.
#include <algorithm>
#include <cstdint>
#include <ctime>

#include "answer/answer.h"
#include "answer_fields.h"
#include "common/json_input.h"
#include "routes.h"
#include "wire/wire.h"

namespace graft::server {
namespace {

using nlohmann::json;

constexpr std::string_view kModelPrefix = "graft/";

// Any message of a conversation: only the last user message's content is
// read (question_of), a string or text parts; the others' contents are not.
json chat_message_schema() {
  const json part = {{"type", "object"},
                     {"required", {"type"}},
                     {"properties", {{"type", {{"type", "string"}}}, {"text", {{"type", "string"}}}}}};
  return {{"type", "object"},
          {"required", {"role"}},
          {"properties",
           {{"role", {{"type", "string"}, {"minLength", 1}}},
            {"content",
             {{"oneOf", {{{"type", "string"}}, {{"type", "array"}, {"items", part}}, {{"type", "null"}}}}}}}}};
}

// The members a chat request may hold: those read, each with its JSON Schema
// (the `graft` member's is the answer fields' schema), and the sampling ones,
// accepted so that a client's defaults do not fail, and not used: the answer
// comes from the scene's evidence and the model settings of this server's config.
struct ReadField {
  std::string_view name;
  bool required;
  json (*schema)(const json& answer_fields);
};
const std::vector<ReadField> kReadFields = {
    {"model", true,
     [](const json&) -> json {
       return {{"type", "string"},
               {"pattern", "^" + std::string(kModelPrefix) + ".+$"},
               {"description", "graft/<scene_id>, as GET /v1/models lists."}};
     }},
    {"messages", true,
     [](const json&) -> json { return {{"type", "array"}, {"minItems", 1}, {"items", chat_message_schema()}}; }},
    {"stream", false, [](const json&) -> json { return {{"type", "boolean"}}; }},
    {"stream_options", false,
     [](const json&) -> json {
       return {{"type", "object"},
               {"additionalProperties", false},
               {"properties", {{"include_usage", {{"type", "boolean"}}}}}};
     }},
    {"n", false, [](const json&) -> json { return {{"type", "integer"}, {"minimum", 1}, {"maximum", 1}}; }},
    {"graft", false, [](const json& answer_fields) { return answer_fields; }}};
const std::vector<std::string_view> kUnusedFields = {
    "temperature", "top_p", "max_tokens", "max_completion_tokens", "presence_penalty", "frequency_penalty",
    "seed", "stop", "user", "metadata", "store", "reasoning_effort", "service_tier"};

const std::vector<std::string_view>& chat_field_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> all;
    for (const ReadField& field : kReadFields) all.push_back(field.name);
    all.insert(all.end(), kUnusedFields.begin(), kUnusedFields.end());
    return all;
  }();
  return names;
}

std::string model_name(const std::string& scene_id) { return std::string(kModelPrefix) + scene_id; }

json model_object(const scene::Scene& scene, std::time_t created) {
  return {{"id", model_name(scene.id())},
          {"object", "model"},
          {"created", created},
          {"owned_by", "graft"},
          {"graft", {{"scene_id", scene.id()}, {"scene_version", scene.version().text()}}}};
}

// The scene a model name names.
std::string scene_of_model(const json_input::Reader& model) {
  const std::string name = model.nonempty_string();
  if (name.compare(0, kModelPrefix.size(), kModelPrefix) != 0 || name.size() == kModelPrefix.size()) {
    throw Error(ErrorKind::NotFound,
                "/model: model '" + name + "' is not served here; the models are graft/<scene_id>, listed by "
                "GET /v1/models",
                {{"field", model.pointer()}});
  }
  return name.substr(kModelPrefix.size());
}

// The text of a message's content: a string, or an array of text parts.
std::string message_text(const json_input::Reader& content) {
  if (content.value().is_string()) return content.string();
  std::string text;
  for (const json_input::Reader& part : content.items()) {
    part.allow_only({"type", "text"});
    const json_input::Reader type = part.field("type");
    if (type.string() != "text")
      type.fail("only text parts are read: GraFT answers from the scene's own evidence, got '" + type.string() + "'");
    if (!text.empty()) text += "\n";
    text += part.field("text").string();
  }
  return text;
}

// The last user message's text: the question.
std::string question_of(const json_input::Reader& messages) {
  const std::vector<json_input::Reader> items = messages.items();
  if (items.empty()) messages.fail("must hold at least one message");
  for (const json_input::Reader& message : items) {
    message.expect_object();
    message.field("role").nonempty_string();
  }
  for (auto it = items.rbegin(); it != items.rend(); ++it) {
    if (it->field("role").string() != "user") continue;
    const json_input::Reader content = it->field("content");
    std::string question = message_text(content);
    if (question.find_first_not_of(" \t\r\n") == std::string::npos) content.fail("the question is empty");
    return question;
  }
  messages.fail("holds no message with role \"user\": the last one is the question");
}

struct ChatRequest {
  std::string scene_id;
  answer::AnswerRequest answer;
  bool stream = false;
  bool include_usage = false;  // stream_options.include_usage
};

ChatRequest parse_chat_request(const json_input::Reader& body) {
  body.allow_only(chat_field_names());
  ChatRequest chat;
  chat.scene_id = scene_of_model(body.field("model"));
  chat.answer.question = question_of(body.field("messages"));
  if (const auto v = body.optional("n")) v->integer(1, 1);  // one answer per question
  if (const auto v = body.optional("stream")) chat.stream = v->boolean();
  if (const auto v = body.optional("stream_options")) {
    v->allow_only({"include_usage"});
    if (const auto usage = v->optional("include_usage")) chat.include_usage = usage->boolean();
  }
  if (const auto graft = body.optional("graft")) {
    graft->allow_only(answer_field_names());
    read_answer_fields(*graft, chat.answer);
  }
  return chat;
}

// The orchestrator names a refused field as /v1/answer's body holds it
// ("/k"); here it is a member of the `graft` extension ("/graft/k").
Error placed_in_chat(const Error& error) {
  const DetailValue* named = error.details().find("field");
  if (!named || !named->text() || named->text()->empty()) return error;
  const std::string field = *named->text();
  const std::string name = field.substr(1, field.find('/', 1) - 1);
  const auto& names = answer_field_names();
  if (std::find(names.begin(), names.end(), name) == names.end()) return error;
  Details placed = error.details();
  placed.set("field", "/graft" + field);
  return Error(error.kind(), error.message(), std::move(placed));
}

// What the chat shows: the answer, or why the rules backbone needs a model.
std::string content_of(const answer::AnswerResult& result) {
  if (!result.needs_model) return result.answer_text;
  return "This needs a model (ask with graft.backbone \"mllm\"): " + result.needs_model_reason;
}

// The answering model call's token counts; zeros for a rules answer.
json usage_of(const answer::AnswerResult& result) {
  const auto count = [&](std::optional<long> answer::ModelUsage::*field) -> std::int64_t {
    if (!result.model || !result.model->usage) return 0;
    const std::optional<long>& value = (*result.model->usage).*field;
    return value && *value > 0 ? *value : 0;
  };
  const std::int64_t prompt = count(&answer::ModelUsage::prompt_tokens);
  const std::int64_t completion = count(&answer::ModelUsage::completion_tokens);
  return {{"prompt_tokens", prompt}, {"completion_tokens", completion}, {"total_tokens", prompt + completion}};
}

// One completion's fields every chunk of its stream repeats too.
json completion_head(const std::string& request_id, const std::string& object, const std::string& model) {
  return {{"id", "chatcmpl-" + request_id}, {"object", object}, {"created", std::time(nullptr)}, {"model", model}};
}

std::string sse_event(const json& data) { return "data: " + data.dump() + "\n\n"; }

// The stream: the role, the content, the finish with the extension, the
// usage when asked for (an empty `choices`, as OpenAI sends it), then [DONE].
std::string chunk_stream(const json& head, const std::string& content, json graft, const json& usage,
                         bool include_usage) {
  const auto chunk = [&](json delta, json finish_reason) {
    json c = head;
    c["choices"] = json::array({{{"index", 0}, {"delta", std::move(delta)}, {"logprobs", nullptr},
                                 {"finish_reason", std::move(finish_reason)}}});
    if (include_usage) c["usage"] = nullptr;
    return c;
  };
  std::string out = sse_event(chunk({{"role", "assistant"}, {"content", ""}}, nullptr));
  out += sse_event(chunk({{"content", content}}, nullptr));
  json last = chunk(json::object(), "stop");
  last["graft"] = std::move(graft);
  out += sse_event(last);
  if (include_usage) {
    json tail = head;
    tail["choices"] = json::array();
    tail["usage"] = usage;
    out += sse_event(tail);
  }
  return out + "data: [DONE]\n\n";
}

}  // namespace

json chat_request_schema(json answer_fields) {
  json properties = json::object();
  json required = json::array();
  for (const ReadField& field : kReadFields) {
    properties[std::string(field.name)] = field.schema(answer_fields);
    if (field.required) required.push_back(field.name);
  }
  for (const std::string_view name : kUnusedFields) {
    properties[std::string(name)] = {{"description", "Accepted; not used."}};
  }
  return {{"type", "object"},
          {"required", std::move(required)},
          {"additionalProperties", false},
          {"properties", std::move(properties)}};
}

// A model's `created`: when this server started (scenes carry their versions besides).
const std::time_t kStarted = std::time(nullptr);

OperationHandler handlers::list_models(const ServerContext& context) {
  return [&context](const OperationCall&) {
    json models = json::array();
    for (const auto& [id, entry] : context.registry.require_catalog()->scenes)
      models.push_back(model_object(*entry.scene, kStarted));
    return OperationReply::json({{"object", "list"}, {"data", std::move(models)}});
  };
}

OperationHandler handlers::get_model(const ServerContext& context) {
  return [&context](const OperationCall& call) {
    const scene::ScenePtr scene = context.scene(call.param("scene_id"));
    OperationReply reply = OperationReply::json(model_object(*scene, kStarted));
    reply.scene_version = scene->version().text();
    return reply;
  };
}

// The front door calls the answer operation's orchestrator directly, as
// POST /v1/answer does: no request goes through HTTP again.
OperationHandler handlers::chat_completions(const ServerContext& context,
                                            std::shared_ptr<const answer::Orchestrator> orchestrator) {
  return [&context, orchestrator](const OperationCall& call) {
    ChatRequest chat = parse_chat_request(json_input::Reader(call.arguments()));
    const std::string& request_id = call.request_id();
    chat.answer.request_id = request_id;
    const scene::ScenePtr scene = context.scene(chat.scene_id);
    answer::AnswerResult result;
    try {
      result = orchestrator->answer(*scene, chat.answer);
    } catch (const Error& error) {
      throw placed_in_chat(error);
    }

    json graft = wire::to_json(*scene, result, chat.answer.include_evidence);
    graft["scene_id"] = scene->id();
    graft["scene_version"] = scene->version().text();
    const std::string content = content_of(result);
    const std::string model = model_name(scene->id());
    if (chat.stream) {
      OperationReply reply = OperationReply::content(
          chunk_stream(completion_head(request_id, "chat.completion.chunk", model), content, std::move(graft),
                       usage_of(result), chat.include_usage),
          "text/event-stream", scene.get());
      reply.headers.emplace_back("Cache-Control", "no-cache");
      return reply;
    }
    json completion = completion_head(request_id, "chat.completion", model);
    completion["choices"] = json::array({{{"index", 0},
                                          {"message", {{"role", "assistant"}, {"content", content}, {"refusal", nullptr}}},
                                          {"logprobs", nullptr},
                                          {"finish_reason", "stop"}}});
    completion["usage"] = usage_of(result);
    completion["graft"] = std::move(graft);
    OperationReply reply = OperationReply::json(std::move(completion));
    reply.scene_version = scene->version().text();
    return reply;
  };
}

}  // namespace graft::server
