// Runs one module call and keeps its typed result as evidence, with the
// images for a model; the JSON and text views of each kind of result.
#include <algorithm>

#include "answer/module_call.h"
#include "bev/bev.h"
#include "common/json_input.h"
#include "ego/ego.h"
#include "tools/tools.h"
#include "wire/wire.h"

namespace graft::answer::detail {
namespace {

using nlohmann::json;

using json_input::Reader;

ModelImage png_image(const bev::Image& image) {
  return {std::string(image.png.begin(), image.png.end()), "image/png"};
}

Evidence bev_relative_direction(const scene::Scene& scene, const ModuleCall& call, const Settings& s) {
  const auto request = wire::read_relative_direction_request(Reader(call.arguments), s.bev.canvas);
  auto result = bev::render_relative_direction(scene, request, s.bev.limits);
  std::vector<ModelImage> images{png_image(result.image)};
  return {Module::Bev, call, std::move(result), std::move(images)};
}

Evidence bev_route(const scene::Scene& scene, const ModuleCall& call, const Settings& s) {
  const auto request = wire::read_route_request(Reader(call.arguments), s.bev.canvas);
  auto result = bev::render_route(scene, request, s.bev.limits);
  std::vector<ModelImage> images{png_image(result.image)};
  return {Module::Bev, call, std::move(result), std::move(images)};
}

Evidence ego_frames(const scene::Scene& scene, const ModuleCall& call, const Settings& s,
                    const ImageReader& images) {
  const Reader args(call.arguments);
  const auto targets = ego::resolve_targets(scene, args.optional_nonempty_strings("classes"),
                                            args.optional_nonempty_strings("object_ids"));
  EgoFrames frames{ego::rank_frames(scene, targets, wire::read_ego_request_params(args, s.ego), s.budgets.max_frame_scores), {}};
  std::vector<ModelImage> read;
  for (const auto& ranked : frames.ranking.frames) {
    if (auto image = images(scene, scene.frames[ranked.position])) {
      read.push_back(std::move(*image));
      frames.shown.push_back(ranked.position);
    }
  }
  return {Module::Ego, call, std::move(frames), std::move(read)};
}

Evidence appearance(const scene::Scene& scene, const ModuleCall& call, const Settings& s) {
  const Reader args(call.arguments);
  return {Module::Ego, call,
          ego::appearance_order(scene, args.optional_nonempty_strings("classes"), wire::read_ego_request_params(args, s.ego)),
          {}};
}

std::string ego_text(const scene::Scene& scene, const EgoFrames& frames) {
  std::string text = "The images are the egocentric video frames that show the queried objects best";
  text += frames.ranking.fallback ? " (none passed the visibility gate: evenly spaced frames instead).\n"
                                  : ", ranked by geometric visibility.\n";
  for (size_t i = 0; i < frames.shown.size(); ++i) {
    const auto& frame = scene.frames[frames.shown[i]];
    text += "Image " + std::to_string(i + 1) + ": frame " + std::to_string(frame.index) + " at t=" +
            std::to_string(frame.timestamp) + " s\n";
  }
  return text;
}

std::string appearance_text(const ego::AppearanceOrder& order) {
  std::string text = "First appearance of each category in the video (frame positions):\n";
  for (const auto& c : order.classes) {
    text += "  " + c.query + ": " +
            (c.first_position ? "frame position " + std::to_string(*c.first_position) : "never seen") + "\n";
  }
  return text;
}

std::string serialized_graph_text(const scene::Scene& scene) {
  json graph = scene::to_native_json(scene);
  graph.erase("frames");  // the baseline reasons over the graph as text alone
  return "The 3D scene graph of the room as JSON (metres, z up; boxes: center, full extents, "
         "rotation quaternion w,x,y,z):\n" + graph.dump();
}

// The JSON view of each kind of result; `scene` for those that name its frames.
struct ResultJson {
  const scene::Scene& scene;
  json operator()(const Refusal& r) const { return {{"error", r.error}}; }
  json operator()(const tools::ToolResult& r) const { return wire::to_json(r); }
  json operator()(const bev::RelativeDirectionResult& r) const { return wire::to_json(r); }
  json operator()(const bev::RouteResult& r) const { return wire::to_json(r); }
  json operator()(const EgoFrames& r) const { return wire::to_json(scene, r.ranking); }
  json operator()(const ego::AppearanceOrder& r) const { return wire::to_json(scene, r); }
  json operator()(const SerializedGraph& r) const { return {{"objects", r.objects}}; }
  json operator()(const VideoFrames& r) const { return {{"frames", r.frames}}; }
};

}  // namespace

json module_call_definitions() {
  json defs = wire::tool_definitions();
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
                          {{"classes", names}, {"k", {{"type", "integer"}, {"minimum", 1}}}},
                          {"classes"}));
  defs.push_back(function("appearance_order",
                          "The order in which object categories first appear in the video.",
                          {{"classes", names}}, {"classes"}));
  return defs;
}

Evidence execute(const scene::Scene& scene, const ModuleCall& call, const Settings& settings,
                 const ImageReader& images) {
  json_input::Reader(call.arguments).expect_object();
  if (call.name == "bev_relative_direction") return bev_relative_direction(scene, call, settings);
  if (call.name == "bev_route") return bev_route(scene, call, settings);
  if (call.name == "ego_frames") return ego_frames(scene, call, settings, images);
  if (call.name == "appearance_order") return appearance(scene, call, settings);
  return {Module::Tools, call, wire::call_tool(scene, call.name, call.arguments), {}};  // NotFound for unknown names
}

Evidence serialized_graph_evidence(const scene::Scene& scene) {
  return {Module::SerializedGraph, {"serialized_graph", json::object()}, SerializedGraph{scene.objects.size()}, {}};
}

Evidence video_evidence(const scene::Scene& scene, int frames, const ImageReader& images) {
  if (scene.frames.empty()) {
    throw Error(ErrorKind::InvalidRequest, "scene '" + scene.id + "' has no frames: the video baseline needs them");
  }
  Evidence e{Module::Video, {"video", {{"k", frames}}}, VideoFrames{}, {}};
  auto& used = std::get<VideoFrames>(e.result).frames;
  const size_t n = scene.frames.size();
  const size_t k = std::min<size_t>(n, static_cast<size_t>(std::max(1, frames)));
  for (size_t i = 0; i < k; ++i) {
    // Evenly spaced, centred in each of k equal spans of the video.
    const auto& frame = scene.frames[(2 * i + 1) * n / (2 * k)];
    if (auto image = images(scene, frame)) {
      e.images.push_back(std::move(*image));
      used.push_back(frame.index);
    }
  }
  return e;
}

json result_json(const scene::Scene& scene, const Evidence& evidence) {
  return std::visit(ResultJson{scene}, evidence.result);
}

std::string evidence_text(const scene::Scene& scene, const Evidence& evidence) {
  if (const auto* tool = evidence.as<tools::ToolResult>()) {
    return "Result of the geometric tool '" + evidence.call.name + "': " + wire::to_json(*tool).dump();
  }
  if (const auto* direction = evidence.as<bev::RelativeDirectionResult>()) return direction->prompt;
  if (const auto* route = evidence.as<bev::RouteResult>()) return route->prompt;
  if (const auto* frames = evidence.as<EgoFrames>()) return ego_text(scene, *frames);
  if (const auto* order = evidence.as<ego::AppearanceOrder>()) return appearance_text(*order);
  if (evidence.as<SerializedGraph>()) return serialized_graph_text(scene);
  if (evidence.as<VideoFrames>()) {
    return "The images are " + std::to_string(evidence.images.size()) +
           " frames sampled uniformly from the video of the room, in time order.";
  }
  return "";  // a refusal: the model is never asked over one
}

}  // namespace graft::answer::detail
