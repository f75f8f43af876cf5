// The answer module's JSON: the module calls a model may route to and their
// reading, the calls' and results' views, the answer reply, the "answer"
// config section, and the formats the orchestrator speaks to a model in.
#include "wire/wire.h"

namespace graft::wire {
namespace {

using nlohmann::json;

// The JSON view of each kind of result; `scene` for those that name its frames.
struct ResultJson {
  const scene::Scene& scene;
  json operator()(const answer::Refusal& r) const { return {{"error", r.error}}; }
  json operator()(const tools::ToolResult& r) const { return to_json(r); }
  json operator()(const bev::RelativeDirectionResult& r) const { return to_json(r); }
  json operator()(const bev::RouteResult& r) const { return to_json(r); }
  json operator()(const answer::EgoFrames& r) const { return to_json(scene, r.ranking); }
  json operator()(const ego::AppearanceOrder& r) const { return to_json(scene, r); }
  json operator()(const answer::SerializedGraph& r) const { return {{"objects", r.objects}}; }
  json operator()(const answer::VideoFrames& r) const { return {{"frames", r.frames}}; }
};

// The arguments of a call the rules router built, as the reply shows them.
struct ArgumentsJson {
  json operator()(const tools::CountCall& c) const {
    return c.class_name ? json{{"class", *c.class_name}} : json::object();
  }
  json operator()(const tools::SizeCall& c) const {
    json args = json::object();
    if (c.class_name) args["class"] = *c.class_name;
    if (c.object_id) args["object_id"] = *c.object_id;
    return args;
  }
  json operator()(const tools::DistanceCall& c) const { return {{"class_a", c.class_a}, {"class_b", c.class_b}}; }
  json operator()(const tools::ProximityCall& c) const { return {{"anchor", c.anchor}, {"candidates", c.candidates}}; }
  json operator()(const tools::RoomCall& c) const {
    return c.room_id ? json{{"room_id", *c.room_id}} : json::object();
  }
  json operator()(const answer::RelativeDirectionCall& c) const {
    const auto& r = c.request;
    return {{"standing", r.standing}, {"facing", r.facing}, {"target", r.target},
            {"classes", r.classes},   {"width", r.width},   {"height", r.height}};
  }
  json operator()(const answer::RouteCall& c) const {
    const auto& r = c.request;
    return {{"start", r.start},
            {"facing", r.facing},
            {"facing_mode", route::facing_mode_name(r.facing_mode)},
            {"waypoints", r.waypoints},
            {"target", r.target},
            {"width", r.width},
            {"height", r.height}};
  }
  json operator()(const answer::EgoFramesCall& c) const {
    json args = {{"classes", c.classes}, {"k", c.params.k}};
    if (!c.object_ids.empty()) args["object_ids"] = c.object_ids;
    return args;
  }
  json operator()(const answer::AppearanceOrderCall& c) const { return {{"classes", c.classes}}; }
  json operator()(const answer::SerializedGraphCall&) const { return json::object(); }
  json operator()(const answer::VideoCall& c) const { return {{"k", c.k}}; }
};

struct AnswerJson {
  json operator()(std::monostate) const { return nullptr; }
  json operator()(const answer::OptionLetter& a) const { return a.letter; }
  json operator()(int count) const { return count; }
  json operator()(double number) const { return number; }
  json operator()(const std::string& text) const { return text; }
};

json call_json(const answer::ModelToolCall& call) {
  // Serialized at the edge from a bounded read, so it parses.
  return json::parse(call.arguments);
}

json usage_json(const answer::ModelUsage& usage) {
  json out = json::object();
  if (usage.prompt_tokens) out["prompt_tokens"] = *usage.prompt_tokens;
  if (usage.completion_tokens) out["completion_tokens"] = *usage.completion_tokens;
  if (usage.attempts) out["attempts"] = *usage.attempts;
  return out;
}

json trace_json(const answer::ModelTrace& model) {
  json out = {{"name", model.name}};
  if (model.raw_reply) out["raw_reply"] = *model.raw_reply;
  if (model.usage) out["usage"] = usage_json(*model.usage);
  if (const auto& call = model.routing_call) {
    out["routing_call"] = {{"id", call->id}, {"name", call->name}, {"arguments", call_json(*call)}};
  }
  return out;
}

json evidence_json(const scene::Scene& scene, const answer::AnswerResult& result) {
  const answer::Evidence& evidence = result.evidence;
  // A model's call is shown as it sent it; the rules router's as built.
  const json call = evidence.model_call
                        ? json{{"name", evidence.model_call->name}, {"arguments", call_json(*evidence.model_call)}}
                        : json{{"name", answer::call_name(evidence.call)}, {"arguments", to_json(evidence.call)}};
  json out = {{"call", call},
              {"result", to_json(scene, evidence)},
              {"images", evidence.images.size()},
              {"question", to_json(result.question)}};
  if (result.unparsed_reply) out["unparsed_reply"] = true;
  return out;
}

// A tool call as the module call of the same name.
struct AsModuleCall {
  template <typename ToolCall>
  answer::ModuleCall operator()(const ToolCall& call) const {
    return call;
  }
};

class WireFormats : public answer::ModelFormats {
 public:
  std::string definitions() const override { return module_call_definitions().dump(); }
  answer::ModuleCall read_call(const answer::ModelToolCall& call, const answer::Settings& settings) const override {
    const json arguments = call_json(call);
    return read_module_call(call.name, json_input::Reader(arguments), settings);
  }
  std::string result_text(const scene::Scene& scene, const answer::Evidence& evidence) const override {
    return to_json(scene, evidence).dump();
  }
};

}  // namespace

json module_call_definitions() {
  json defs = tool_definitions();
  auto function = [](const char* name, const char* description, json properties,
                     std::vector<std::string> required) {
    return json{{"type", "function"},
                {"function",
                 {{"name", name},
                  {"description", description},
                  {"parameters",
                   {{"type", "object"}, {"properties", properties}, {"required", required},
                    {"additionalProperties", false}}}}}};
  };
  const json name = {{"type", "string"}, {"description", "an object class in the scene, or an object id"}};
  const json names = {{"type", "array"}, {"items", {{"type", "string"}}}};
  defs.push_back(function("bev_relative_direction",
                          "Render a heading-aligned bird's-eye view: standing at one object, facing "
                          "another, with an arrow to the target. For relative-direction questions.",
                          {{"standing", name}, {"facing", name}, {"target", name}, {"classes", names}},
                          {"standing", "facing", "target"}));
  defs.push_back(function("bev_route",
                          "Render a bird's-eye view of a route from a start object through waypoints "
                          "to a target, aligned to the initial heading. For route-planning questions.",
                          {{"start", name},
                           {"facing", name},
                           {"facing_mode",
                            {{"type", "string"},
                             {"enum", {"toward", "back_to"}},
                             {"description", "'back_to' when the question says 'with your back to' the facing object"}}},
                           {"waypoints", names},
                           {"target", name}},
                          {"start", "facing", "target"}));
  defs.push_back(function("ego_frames",
                          "Retrieve the egocentric video frames that show the given objects best. "
                          "For questions about what objects look like or where they are.",
                          {{"classes", names}, {"k", {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxRequestedFrames}}}},
                          {"classes"}));
  defs.push_back(function("appearance_order",
                          "The order in which object categories first appear in the video.",
                          {{"classes", names}}, {"classes"}));
  return defs;
}

answer::ModuleCall read_module_call(const std::string& name, const json_input::Reader& arguments,
                                    const answer::Settings& settings) {
  arguments.expect_object();
  if (name == "bev_relative_direction") {
    return answer::RelativeDirectionCall{read_relative_direction_request(arguments, settings.bev.canvas)};
  }
  if (name == "bev_route") return answer::RouteCall{read_route_request(arguments, settings.bev.canvas)};
  if (name == "ego_frames") {
    answer::EgoFramesCall call;
    call.classes = arguments.optional_nonempty_strings("classes");
    call.object_ids = arguments.optional_nonempty_strings("object_ids");
    call.params = read_ego_request_params(arguments, settings.ego);
    return call;
  }
  if (name == "appearance_order") {
    return answer::AppearanceOrderCall{arguments.optional_nonempty_strings("classes"),
                                       read_ego_request_params(arguments, settings.ego)};
  }
  return std::visit(AsModuleCall{}, read_tool_call(name, arguments));  // NotFound for unknown names
}

json to_json(const answer::ModuleCall& call) { return std::visit(ArgumentsJson{}, call); }

json to_json(const scene::Scene& scene, const answer::Evidence& evidence) {
  return std::visit(ResultJson{scene}, evidence.result);
}

json to_json(const scene::Scene& scene, const answer::AnswerResult& result, bool include_evidence) {
  json out = {{"answer", std::visit(AnswerJson{}, result.answer)},
              {"answer_text", result.answer_text},
              {"family", query::family_name(result.family)},
              {"module", answer::module_name(result.evidence.module)},
              {"backbone", result.backbone},
              {"needs_model", result.needs_model},
              {"timings_ms",
               {{"parse", result.timings.parse_ms},
                {"evidence", result.timings.evidence_ms},
                {"model", result.timings.model_ms},
                {"total", result.timings.total_ms}}}};
  if (result.needs_model) out["needs_model_reason"] = result.needs_model_reason;
  if (include_evidence) out["evidence"] = evidence_json(scene, result);
  if (result.model) out["model"] = trace_json(*result.model);
  return out;
}

answer::Budgets read_budgets(const json_input::Reader& section) {
  section.allow_only({"max_k", "video_frames", "max_frame_scores"});
  answer::Budgets budgets;
  budgets.max_k = static_cast<int>(section.field("max_k").integer(1, 1000));
  budgets.video_frames = static_cast<int>(section.field("video_frames").integer(1, budgets.max_k));
  budgets.max_frame_scores =
      static_cast<std::size_t>(section.field("max_frame_scores").integer(1000, 1000000000000LL));
  return budgets;
}

json to_json(const answer::Budgets& budgets) {
  return {{"max_k", budgets.max_k},
          {"video_frames", budgets.video_frames},
          {"max_frame_scores", budgets.max_frame_scores}};
}

std::shared_ptr<const answer::ModelFormats> model_formats() {
  static const auto formats = std::make_shared<const WireFormats>();
  return formats;
}

}  // namespace graft::wire
