#include <algorithm>
#include <chrono>

#include "answer/answer.h"
#include "answer/module_call.h"
#include "common/json_input.h"
#include "ego/ego.h"

namespace graft::answer {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The request's modes, read once: the later steps switch on enums, not strings.
enum class BackboneKind { Rules, Mllm };
enum class Routing { Rules, Model };
enum class Method { Graft, SerializedGraph, Video, Tools, Bev, Ego };

struct Modes {
  BackboneKind backbone = BackboneKind::Rules;
  Routing routing = Routing::Rules;
  Method method = Method::Graft;
};

template <typename Enum>
Enum one_of(const std::string& field, const std::string& value,
            std::initializer_list<std::pair<const char*, Enum>> allowed) {
  std::string list;
  for (const auto& [name, mode] : allowed) {
    if (value == name) return mode;
    list += std::string(list.empty() ? "" : ", ") + name;
  }
  throw Error(ErrorKind::BadArgument,
              "'" + field + "' must be one of " + list + " (got '" + value + "')",
              {{"field", "/" + field}});
}

Modes read_modes(const AnswerRequest& request, const Settings& settings, bool has_model) {
  Modes modes;
  modes.backbone = one_of<BackboneKind>("backbone", request.backbone,
                                        {{"rules", BackboneKind::Rules}, {"mllm", BackboneKind::Mllm}});
  modes.routing = one_of<Routing>("routing", request.routing, {{"rules", Routing::Rules}, {"model", Routing::Model}});
  modes.method = one_of<Method>("method", request.method,
                                {{"graft", Method::Graft},
                                 {"serialized_graph", Method::SerializedGraph},
                                 {"video", Method::Video},
                                 {"tools", Method::Tools},
                                 {"bev", Method::Bev},
                                 {"ego", Method::Ego}});
  if (request.k && (*request.k < 1 || *request.k > settings.budgets.max_k)) {
    throw Error(ErrorKind::BadArgument,
                "'k' must be between 1 and " + std::to_string(settings.budgets.max_k), {{"field", "/k"}});
  }
  if ((modes.backbone == BackboneKind::Mllm || modes.routing == Routing::Model) && !has_model) {
    throw Error(ErrorKind::BadArgument,
                "no model is configured: set model.base_url in the server config to use "
                "backbone 'mllm' or routing 'model'");
  }
  if (modes.routing == Routing::Model && modes.method != Method::Graft) {
    throw Error(ErrorKind::BadArgument, "'routing' 'model' applies to method 'graft' only");
  }
  return modes;
}

std::optional<Module> forced_module(Method method) {
  switch (method) {
    case Method::Tools: return Module::Tools;
    case Method::Bev: return Module::Bev;
    case Method::Ego: return Module::Ego;
    default: return std::nullopt;
  }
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

Orchestrator::Orchestrator(Settings settings, std::shared_ptr<const Backbone> model,
                           std::shared_ptr<const ModelFormats> formats, ImageReader images)
    : settings_(std::move(settings)), model_(std::move(model)), formats_(std::move(formats)), images_(std::move(images)) {
  if (model_ && !formats_) throw Error(ErrorKind::Internal, "a model backbone needs the formats of its messages");
}

namespace {

struct Gathered {
  Evidence evidence;
  double model_ms = 0;  // spent choosing the call, when the model chose it
};

// The model chooses ONE module call (paper: never chained; extra calls are
// ignored). A call that fails on its arguments is the model's fault: a 502.
Gathered route_by_model(const scene::Scene& scene, const query::ParsedQuestion& parsed, const Backbone& model,
                        const ModelFormats& formats, const Settings& settings, const ImageReader& images,
                        const std::string& request_id) {
  ModelRequest routing;
  routing.request_id = request_id;
  routing.messages = {user_turn(std::string(kRoutingInstruction) + "\n\n" + question_block(parsed))};
  routing.tools = formats.definitions();
  const ModelReply reply = model.complete(routing);
  if (reply.tool_calls.empty()) {
    throw Error(ErrorKind::Upstream, "the model chose no module for routing (it replied: '" +
                                         reply.text.substr(0, 200) + "')");
  }
  const ModelToolCall& chosen = reply.tool_calls.front();
  auto model_fault = [&chosen](const std::string& why, Details details) {
    // The arguments as the model sent them (serialized at the edge, so they parse).
    details.set("call", Details{{"name", chosen.name}, {"arguments", JsonText{chosen.arguments}}});
    return Error(ErrorKind::Upstream, "the model's call '" + chosen.name + "' failed: " + why, std::move(details));
  };
  Gathered gathered;
  gathered.model_ms = reply.latency_ms;
  try {
    gathered.evidence = detail::execute(scene, formats.read_call(chosen, settings), settings, images);
  } catch (const json_input::InputError& e) {
    throw model_fault(e.what(), {{"field", e.where()}});
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::BadArgument && e.kind() != ErrorKind::NotFound &&
        e.kind() != ErrorKind::Unparseable) {
      throw;
    }
    throw model_fault(e.what(), e.details());
  }
  gathered.evidence.model_call = chosen;
  return gathered;
}

// The rules router's call for the question. The module may refuse a role the
// question leaves undetermined (a class of several instances, an empty
// phrase): that is why a model is needed, not a fault of the request.
Evidence rules_routed(const scene::Scene& scene, const query::ParsedQuestion& parsed, Module module,
                      const std::optional<int>& k, const std::string& undetermined, const Settings& settings,
                      const ImageReader& images) {
  const ModuleCall call = detail::call_for(parsed, module, settings, k);
  auto refused = [&](const std::exception& e) {
    return Evidence{module, call, std::nullopt, Refusal{e.what()}, {}};
  };
  try {
    return detail::execute(scene, call, settings, images);
  } catch (const json_input::InputError& e) {
    if (undetermined.empty()) throw;
    return refused(e);
  } catch (const Error& e) {
    if (undetermined.empty() || (e.kind() != ErrorKind::BadArgument && e.kind() != ErrorKind::NotFound)) throw;
    return refused(e);
  }
}

// The final model turn: the evidence as text and images, after the routing
// call and its result when the model chose the module. Returns the model's ms.
double answer_by_model(const scene::Scene& scene, const query::ParsedQuestion& parsed, const Evidence& evidence,
                       const Backbone& model, const ModelFormats& formats, const Settings& settings,
                       const std::string& request_id, AnswerResult& result) {
  const std::string instruction = detail::model_instruction(parsed, scene, evidence, formats);
  const std::vector<ModelImage> images(
      evidence.images.begin(),
      evidence.images.begin() + std::min<size_t>(evidence.images.size(), settings.max_images));
  ModelRequest final_turn;
  final_turn.request_id = request_id;
  if (evidence.model_call) {
    ModelMessage called;
    called.role = "assistant";
    called.tool_calls = {*evidence.model_call};
    ModelMessage tool_result;
    tool_result.role = "tool";
    tool_result.tool_call_id = evidence.model_call->id;
    tool_result.text = formats.result_text(scene, evidence);  // the result as the reply shows it
    final_turn.messages = {user_turn(question_block(parsed)), called, tool_result, user_turn(instruction, images)};
  } else {
    final_turn.messages = {user_turn(instruction, images)};
  }
  const ModelReply reply = model.complete(final_turn);
  result.answer = detail::normalise_reply(parsed, reply.text);
  result.answer_text = reply.text;
  result.model = ModelTrace{reply.model.empty() ? model.name() : reply.model, reply.text, reply.usage, std::nullopt};
  result.unparsed_reply = std::holds_alternative<std::monostate>(result.answer);
  return reply.latency_ms;
}

}  // namespace

AnswerResult Orchestrator::answer(const scene::Scene& scene, const AnswerRequest& request) const {
  const auto start = Clock::now();
  const Modes modes = read_modes(request, settings_, model_ != nullptr);

  AnswerResult result;
  result.backbone = request.backbone;
  result.question = query::parse_question(request.question, request.options, scene);
  const query::ParsedQuestion& parsed = result.question;
  result.family = parsed.family;
  // Only the rules backbone holds back; a model reads the evidence either way.
  const std::string undetermined =
      modes.backbone == BackboneKind::Rules ? detail::undetermined(parsed, scene) : "";
  result.timings.parse_ms = ms_since(start);
  // A model-backed answer takes its place among the model's calls before any
  // evidence is gathered: when the model is saturated the caller hears so at
  // once, and no BEV is rendered for an answer that will not be made.
  const bool uses_model = modes.backbone != BackboneKind::Rules || modes.routing == Routing::Model;
  const std::unique_ptr<Backbone::Admission> admission = uses_model ? model_->admit() : nullptr;

  // Gather the evidence from ONE module (or a baseline's input).
  const auto evidence_start = Clock::now();
  Gathered gathered;
  if (modes.method == Method::SerializedGraph) {
    gathered.evidence = detail::serialized_graph_evidence(scene);
  } else if (modes.method == Method::Video) {
    gathered.evidence = detail::video_evidence(scene, request.k.value_or(settings_.budgets.video_frames), images_);
  } else if (modes.routing == Routing::Model) {
    gathered = route_by_model(scene, parsed, *model_, *formats_, settings_, images_, request.request_id);
  } else {
    const Module module = forced_module(modes.method).value_or(route_family(parsed.family));
    gathered.evidence = rules_routed(scene, parsed, module, request.k, undetermined, settings_, images_);
  }
  result.evidence = std::move(gathered.evidence);
  const Evidence& evidence = result.evidence;
  result.timings.evidence_ms = ms_since(evidence_start) - gathered.model_ms;

  double model_ms = gathered.model_ms;
  if (modes.backbone == BackboneKind::Rules) {
    std::string why_not = undetermined;
    if (why_not.empty()) result.answer = detail::rules_answer(parsed, evidence, result.answer_text, why_not);
    result.needs_model = std::holds_alternative<std::monostate>(result.answer);
    if (result.needs_model) result.needs_model_reason = why_not;
  } else {
    model_ms += answer_by_model(scene, parsed, evidence, *model_, *formats_, settings_, request.request_id, result);
  }
  if (evidence.model_call) {
    if (!result.model) result.model = ModelTrace{model_->name(), std::nullopt, std::nullopt, std::nullopt};
    result.model->routing_call = evidence.model_call;
  }
  result.timings.model_ms = model_ms;
  result.timings.total_ms = ms_since(start);
  return result;
}

ImageReader file_image_reader() {
  return [](const scene::Scene& scene, const scene::Frame& frame) -> std::optional<ModelImage> {
    try {
      ego::FrameImage image = ego::read_frame_image(scene, frame.index);
      return ModelImage{std::move(image.bytes), std::move(image.content_type)};
    } catch (const Error&) {
      return std::nullopt;  // a frame without a servable image is left out of the evidence
    }
  };
}

}  // namespace graft::answer
