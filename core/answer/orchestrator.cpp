#include <chrono>
#include <fstream>

#include "answer/answer.h"
#include "answer/module_call.h"
#include "common/json_input.h"

namespace graft::answer {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void require_one_of(const std::string& field, const std::string& value,
                    std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += std::string(list.empty() ? "" : ", ") + a;
  }
  throw Error(ErrorKind::InvalidRequest,
              "'" + field + "' must be one of " + list + " (got '" + value + "')",
              {{"field", "/" + field}});
}

std::optional<Module> forced_module(const std::string& method) {
  if (method == "tools") return Module::Tools;
  if (method == "bev") return Module::Bev;
  if (method == "ego") return Module::Ego;
  return std::nullopt;
}

const char* kRoutingInstruction =
    "You answer questions about a 3D indoor scene. Choose exactly ONE of the functions to gather "
    "the evidence this question needs: a geometric tool for counts, sizes, distances and room "
    "size; a bird's-eye view for relative directions and routes; egocentric frames for what "
    "objects look like or the order they appear in. Call it once; you will then see its result.";

ModelMessage user_turn(std::string text, std::vector<ModelImage> images = {}) {
  ModelMessage m;
  m.role = "user";
  m.text = std::move(text);
  m.images = std::move(images);
  return m;
}

std::string question_block(const query::ParsedQuestion& q) {
  std::string text = "Question: " + q.question + "\n";
  if (!q.options.empty()) {
    text += "Options:\n";
    for (const auto& o : q.options) text += std::string(1, o.letter) + ". " + o.text + "\n";
  }
  return text;
}

}  // namespace

const char* module_name(Module module) {
  switch (module) {
    case Module::Tools: return "tools";
    case Module::Bev: return "bev";
    case Module::Ego: return "ego";
    case Module::SerializedGraph: return "serialized_graph";
    case Module::Video: return "video";
  }
  return "tools";
}

Module route_family(query::Family family) {
  using query::Family;
  switch (family) {
    case Family::ObjectCounting:
    case Family::ObjectAbsDistance:
    case Family::ObjectSizeEstimation:
    case Family::RoomSizeEstimation:
    case Family::ObjectRelDistance: return Module::Tools;
    case Family::ObjectRelDirectionHard:
    case Family::ObjectRelDirectionMedium:
    case Family::ObjectRelDirectionEasy:
    case Family::RoutePlanning: return Module::Bev;
    case Family::ObjAppearanceOrder:
    case Family::VisualAttribute:
    case Family::ObjectLocation:
    case Family::ObjectQuery: return Module::Ego;
  }
  return Module::Tools;
}

json AnswerResult::to_json(bool include_evidence) const {
  json out = {{"answer", answer},         {"answer_text", answer_text}, {"family", family},
              {"module", module},         {"backbone", backbone},       {"needs_model", needs_model},
              {"timings_ms",
               {{"parse", timings.parse_ms},
                {"evidence", timings.evidence_ms},
                {"model", timings.model_ms},
                {"total", timings.total_ms}}}};
  if (include_evidence) out["evidence"] = evidence;
  if (!model.is_null()) out["model"] = model;
  return out;
}

Orchestrator::Orchestrator(Settings settings, std::shared_ptr<const Backbone> model,
                           ImageReader images)
    : settings_(std::move(settings)), model_(std::move(model)), images_(std::move(images)) {}

json Orchestrator::routing_tools() const { return detail::module_call_definitions(); }

AnswerResult Orchestrator::answer(const scene::Scene& scene, const AnswerRequest& request) const {
  const auto start = Clock::now();
  require_one_of("backbone", request.backbone, {"rules", "mllm"});
  require_one_of("routing", request.routing, {"rules", "model"});
  require_one_of("method", request.method,
                 {"graft", "serialized_graph", "video", "tools", "bev", "ego"});
  if (request.k && (*request.k < 1 || *request.k > settings_.max_k)) {
    throw Error(ErrorKind::InvalidRequest,
                "'k' must be between 1 and " + std::to_string(settings_.max_k), {{"field", "/k"}});
  }
  const bool wants_model = request.backbone == "mllm" || request.routing == "model";
  if (wants_model && !model_) {
    throw Error(ErrorKind::InvalidRequest,
                "no model is configured: set model.base_url in the server config to use "
                "backbone 'mllm' or routing 'model'");
  }
  if (request.routing == "model" && request.method != "graft") {
    throw Error(ErrorKind::InvalidRequest, "'routing' 'model' applies to method 'graft' only");
  }

  AnswerResult result;
  result.backbone = request.backbone;
  const query::ParsedQuestion parsed = query::parse_question(request.question, request.options, scene);
  result.family = query::family_name(parsed.family);
  result.timings.parse_ms = ms_since(start);

  // Gather the evidence from ONE module (or a baseline's input).
  const auto evidence_start = Clock::now();
  detail::Evidence evidence;
  json routing_call;
  double model_ms = 0;
  if (request.method == "serialized_graph") {
    evidence = detail::serialized_graph_evidence(scene);
  } else if (request.method == "video") {
    evidence = detail::video_evidence(scene, request.k.value_or(settings_.video_frames), images_);
  } else if (request.routing == "model") {
    ModelRequest routing;
    routing.messages = {user_turn(std::string(kRoutingInstruction) + "\n\n" + question_block(parsed))};
    routing.tools = routing_tools();
    const ModelReply reply = model_->complete(routing);
    model_ms += reply.latency_ms;
    if (reply.tool_calls.empty()) {
      throw Error(ErrorKind::Upstream, "the model chose no module for routing (it replied: '" +
                                           reply.text.substr(0, 200) + "')");
    }
    // One call, never chained (paper): extra calls are ignored.
    const ModelToolCall& chosen = reply.tool_calls.front();
    detail::ModuleCall call{chosen.name, chosen.arguments};
    // The model's call, not the client's request, was at fault: a 502 with the reason.
    auto model_fault = [&chosen](const std::string& why, json details) {
      details["call"] = {{"name", chosen.name}, {"arguments", chosen.arguments}};
      return Error(ErrorKind::Upstream, "the model's call '" + chosen.name + "' failed: " + why,
                   std::move(details));
    };
    try {
      evidence = detail::execute(scene, call, settings_, images_);
    } catch (const json_input::InputError& e) {
      throw model_fault(e.what(), {{"field", e.where()}});
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::InvalidRequest && e.kind() != ErrorKind::NotFound &&
          e.kind() != ErrorKind::Unprocessable) {
        throw;
      }
      throw model_fault(e.what(), e.details().is_object() ? e.details() : json::object());
    }
    routing_call = {{"id", chosen.id}, {"name", chosen.name}, {"arguments", chosen.arguments}};
  } else {
    const Module module = forced_module(request.method).value_or(route_family(parsed.family));
    evidence = detail::execute(scene, detail::call_for(parsed, module, settings_, request.k),
                               settings_, images_);
  }
  result.module = module_name(evidence.module);
  result.timings.evidence_ms = ms_since(evidence_start) - model_ms;
  result.evidence = {{"call", {{"name", evidence.call.name}, {"arguments", evidence.call.arguments}}},
                     {"result", evidence.data},
                     {"images", evidence.images.size()},
                     {"question", parsed.to_json()}};

  if (request.backbone == "rules") {
    std::string why_not;
    result.answer = detail::rules_answer(parsed, evidence, result.answer_text, why_not);
    result.needs_model = result.answer.is_null();
    if (result.needs_model) result.evidence["needs_model_reason"] = why_not;
  } else {
    ModelRequest final_turn;
    const std::string instruction = detail::model_instruction(parsed, evidence);
    std::vector<ModelImage> images(evidence.images.begin(),
                                   evidence.images.begin() +
                                       std::min<size_t>(evidence.images.size(), settings_.max_images));
    if (!routing_call.is_null()) {
      // Echo the chosen call and answer it with the module's evidence.
      ModelMessage ask = user_turn(question_block(parsed));
      ModelMessage called;
      called.role = "assistant";
      called.tool_calls = {{routing_call["id"], routing_call["name"], routing_call["arguments"]}};
      ModelMessage tool_result;
      tool_result.role = "tool";
      tool_result.tool_call_id = routing_call["id"];
      tool_result.text = evidence.data.dump();
      final_turn.messages = {ask, called, tool_result, user_turn(instruction, images)};
    } else {
      final_turn.messages = {user_turn(instruction, images)};
    }
    const ModelReply reply = model_->complete(final_turn);
    model_ms += reply.latency_ms;
    result.answer = detail::normalise_reply(parsed, reply.text);
    result.answer_text = reply.text;
    result.model = {{"name", reply.model.empty() ? model_->name() : reply.model},
                    {"raw_reply", reply.text},
                    {"usage", reply.usage}};
    if (result.answer.is_null()) result.evidence["unparsed_reply"] = true;
  }
  if (!routing_call.is_null()) {
    if (result.model.is_null()) result.model = {{"name", model_->name()}};
    result.model["routing_call"] = routing_call;
  }
  result.timings.model_ms = model_ms;
  result.timings.total_ms = ms_since(start);
  return result;
}

ImageReader file_image_reader() {
  return [](const scene::Scene& scene, const scene::Frame& frame) -> std::optional<ModelImage> {
    const auto path = scene.resolve_inside(frame.image_path);
    if (!path) return std::nullopt;
    std::ifstream in(*path, std::ios::binary);
    if (!in) return std::nullopt;
    ModelImage image;
    image.bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    image.mime = path->extension() == ".png" ? "image/png" : "image/jpeg";
    return image;
  };
}

}  // namespace graft::answer
