// Runs one module call and keeps its typed result as evidence, with the
// images for a model; the text a model reads of each kind of result.
#include <algorithm>

#include "answer/module_call.h"
#include "common/json_input.h"

namespace graft::answer::detail {
namespace {

ModelImage png_image(const bev::Image& image) {
  return {std::string(image.png.begin(), image.png.end()), "image/png"};
}

// The refusals a model's arguments get at the edge, held to the rules
// router's own calls too, so an empty phrase reads alike either way.
void require_name(const std::string& value, const char* field) {
  if (value.empty()) throw json_input::InputError(std::string("/") + field, "must be a non-empty string");
}

void require_names(const std::vector<std::string>& values, const char* field) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i].empty()) {
      throw json_input::InputError(std::string("/") + field + "/" + std::to_string(i), "must be a non-empty string");
    }
  }
}

// Each call runs in its module; `call` is the whole call, kept as evidence.
struct Runner {
  const scene::Scene& scene;
  const ModuleCall& call;
  const Settings& settings;
  const ImageReader& images;

  Evidence tool(const tools::ToolCall& tool_call) const {
    return {Module::Tools, call, std::nullopt, tools::run(scene, tool_call), {}};
  }
  Evidence operator()(const tools::CountCall& c) const { return tool(c); }
  Evidence operator()(const tools::SizeCall& c) const { return tool(c); }
  Evidence operator()(const tools::DistanceCall& c) const { return tool(c); }
  Evidence operator()(const tools::ProximityCall& c) const { return tool(c); }
  Evidence operator()(const tools::RoomCall& c) const { return tool(c); }

  // A BEV render, with its image for a model.
  template <typename BevResult>
  Evidence rendered(BevResult result) const {
    std::vector<ModelImage> read{png_image(result.image)};
    return {Module::Bev, call, std::nullopt, std::move(result), std::move(read)};
  }
  Evidence operator()(const RelativeDirectionCall& c) const {
    require_name(c.request.standing, "standing");
    require_name(c.request.facing, "facing");
    require_name(c.request.target, "target");
    require_names(c.request.classes, "classes");
    return rendered(bev::render_relative_direction(scene, c.request, settings.bev.limits));
  }
  Evidence operator()(const RouteCall& c) const {
    require_name(c.request.start, "start");
    require_name(c.request.facing, "facing");
    require_names(c.request.waypoints, "waypoints");
    require_name(c.request.target, "target");
    return rendered(bev::render_route(scene, c.request, settings.bev.limits));
  }

  Evidence operator()(const EgoFramesCall& c) const {
    require_names(c.classes, "classes");
    require_names(c.object_ids, "object_ids");
    const auto targets = ego::resolve_targets(scene, c.classes, c.object_ids);
    EgoFrames frames{ego::rank_frames(scene, targets, c.params, settings.budgets.max_frame_scores), {}};
    std::vector<ModelImage> read;
    for (const auto& ranked : frames.ranking.frames) {
      if (auto image = images(scene, scene.frames()[ranked.position])) {
        read.push_back(std::move(*image));
        frames.shown.push_back(ranked.position);
      }
    }
    return {Module::Ego, call, std::nullopt, std::move(frames), std::move(read)};
  }

  Evidence operator()(const AppearanceOrderCall& c) const {
    require_names(c.classes, "classes");
    return {Module::Ego, call, std::nullopt, ego::appearance_order(scene, c.classes, c.params), {}};
  }

  Evidence operator()(const SerializedGraphCall&) const { return serialized_graph_evidence(scene); }
  Evidence operator()(const VideoCall& c) const { return video_evidence(scene, c.k, images); }
};

std::string ego_text(const scene::Scene& scene, const EgoFrames& frames) {
  std::string text = "The images are the egocentric video frames that show the queried objects best";
  text += frames.ranking.fallback ? " (none passed the visibility gate: evenly spaced frames instead).\n"
                                  : ", ranked by geometric visibility.\n";
  for (size_t i = 0; i < frames.shown.size(); ++i) {
    const auto& frame = scene.frames()[frames.shown[i]];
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
  // The graph without its frames: the baseline reasons over the graph as text alone.
  return "The 3D scene graph of the room as JSON (metres, z up; boxes: center, full extents, "
         "rotation quaternion w,x,y,z):\n" + scene::native_graph_text(scene);
}

struct Name {
  const char* operator()(const tools::CountCall& c) const { return tools::tool_name(c); }
  const char* operator()(const tools::SizeCall& c) const { return tools::tool_name(c); }
  const char* operator()(const tools::DistanceCall& c) const { return tools::tool_name(c); }
  const char* operator()(const tools::ProximityCall& c) const { return tools::tool_name(c); }
  const char* operator()(const tools::RoomCall& c) const { return tools::tool_name(c); }
  const char* operator()(const RelativeDirectionCall&) const { return "bev_relative_direction"; }
  const char* operator()(const RouteCall&) const { return "bev_route"; }
  const char* operator()(const EgoFramesCall&) const { return "ego_frames"; }
  const char* operator()(const AppearanceOrderCall&) const { return "appearance_order"; }
  const char* operator()(const SerializedGraphCall&) const { return "serialized_graph"; }
  const char* operator()(const VideoCall&) const { return "video"; }
};

}  // namespace

Evidence execute(const scene::Scene& scene, const ModuleCall& call, const Settings& settings,
                 const ImageReader& images) {
  return std::visit(Runner{scene, call, settings, images}, call);
}

Evidence serialized_graph_evidence(const scene::Scene& scene) {
  return {Module::SerializedGraph, SerializedGraphCall{}, std::nullopt, SerializedGraph{scene.objects().size()}, {}};
}

Evidence video_evidence(const scene::Scene& scene, int frames, const ImageReader& images) {
  if (scene.frames().empty()) {
    throw Error(ErrorKind::BadArgument, "scene '" + scene.id() + "' has no frames: the video baseline needs them");
  }
  Evidence e{Module::Video, VideoCall{frames}, std::nullopt, VideoFrames{}, {}};
  auto& used = std::get<VideoFrames>(e.result).frames;
  const size_t n = scene.frames().size();
  const size_t k = std::min<size_t>(n, static_cast<size_t>(std::max(1, frames)));
  for (size_t i = 0; i < k; ++i) {
    // Evenly spaced, centred in each of k equal spans of the video.
    const auto& frame = scene.frames()[(2 * i + 1) * n / (2 * k)];
    if (auto image = images(scene, frame)) {
      e.images.push_back(std::move(*image));
      used.push_back(frame.index);
    }
  }
  return e;
}

std::string evidence_text(const scene::Scene& scene, const Evidence& evidence, const ModelFormats& formats) {
  if (evidence.as<tools::ToolResult>()) {
    return std::string("Result of the geometric tool '") + call_name(evidence.call) +
           "': " + formats.result_text(scene, evidence);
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

namespace graft::answer {

const char* call_name(const ModuleCall& call) { return std::visit(detail::Name{}, call); }

}  // namespace graft::answer
