// The ego module's parameters as requests and the config give them; the
// views of rankings and appearance orders, with every score component; and
// pages of frame metadata.
#include <algorithm>

#include "wire/wire.h"

namespace graft::wire {
namespace {

using ego::AppearanceOrder;
using ego::RankedFrame;
using ego::Ranking;

nlohmann::json target_json(const scene::Scene& scene, const scene::ObjectNode& object) {
  return {{"object_id", object.id}, {"class", object.label}, {"label", scene.instance_label(object)}};
}

nlohmann::json frame_ref(const scene::Scene& scene, size_t position) {
  const scene::Frame& frame = scene.frames()[position];
  return {{"index", frame.index}, {"position", position}, {"timestamp", frame.timestamp}, {"image", frame.image_path}};
}

}  // namespace

ego::Params read_ego_params(const json_input::Reader& overrides, const ego::Params& base) {
  if (overrides.value().is_null()) return base;
  overrides.allow_only({"d_min", "d_max", "cos_tau", "min_corners", "dedup_window",
                        "visibility_threshold", "k"});
  ego::Params p = base;
  if (auto v = overrides.optional("d_min")) p.d_min = v->number();
  if (auto v = overrides.optional("d_max")) p.d_max = v->number();
  if (auto v = overrides.optional("cos_tau")) p.cos_tau = v->number();
  if (auto v = overrides.optional("min_corners")) p.min_corners = static_cast<int>(v->integer(0, 8));
  if (auto v = overrides.optional("dedup_window")) p.dedup_window = static_cast<int>(v->integer(0, kMaxEgoCount));
  if (auto v = overrides.optional("visibility_threshold")) p.visibility_threshold = v->number();
  if (auto v = overrides.optional("k")) p.k = static_cast<int>(v->integer(1, kMaxEgoCount));
  p.validate(overrides.pointer());
  return p;
}

ego::Params read_ego_request_params(const json_input::Reader& body, const ego::Params& base) {
  ego::Params params = base;
  if (const auto overrides = body.optional("params")) params = read_ego_params(*overrides, base);
  if (const auto k = body.optional("k")) params.k = static_cast<int>(k->integer(1, kMaxRequestedFrames));
  params.validate();
  return params;
}

nlohmann::json to_json(const ego::Params& p) {
  return {{"d_min", p.d_min},
          {"d_max", p.d_max},
          {"cos_tau", p.cos_tau},
          {"min_corners", p.min_corners},
          {"dedup_window", p.dedup_window},
          {"visibility_threshold", p.visibility_threshold},
          {"k", p.k}};
}

nlohmann::json to_json(const ego::ViewScore& view) {
  nlohmann::json out = {
      {"visible", view.visible},
      {"n", view.corners_in_image},
      {"d", view.distance},
      {"cos_angle", view.cos_angle},
      {"gate", {{"corners", view.corners_pass}, {"depth", view.depth_pass}, {"angle", view.angle_pass},
                {"listed", view.listed}}},
      {"prox", view.proximity},
      {"ctr", view.centrality},
      {"cov", view.coverage},
      {"score", view.score},
  };
  if (view.anchor_pixel) {
    out["pixel"] = {view.anchor_pixel->x(), view.anchor_pixel->y()};
    out["pixel_source"] = view.anchor_is_center ? "center" : "corner_centroid";
  } else {
    out["pixel"] = nullptr;
    out["pixel_source"] = nullptr;
  }
  return out;
}

nlohmann::json frames_page(const scene::Scene& scene, long offset, long limit) {
  ego::require_frames(scene);
  if (offset < 0) throw Error(ErrorKind::BadArgument, "query parameter 'offset' must be >= 0", {{"parameter", "offset"}});
  if (limit < 1 || limit > kMaxFramesPage) {
    throw Error(ErrorKind::BadArgument, "query parameter 'limit' must be in [1, " + std::to_string(kMaxFramesPage) + "]",
                {{"parameter", "limit"}});
  }
  const size_t total = scene.frames().size();
  const size_t begin = std::min(total, static_cast<size_t>(offset));
  const size_t end = begin + std::min(total - begin, static_cast<size_t>(limit));
  // The frames' JSON is the native format's, so a client reads one encoding.
  scene::SceneBuilder page;
  page.id() = scene.id();
  page.frames() = std::vector<scene::Frame>(scene.frames().begin() + static_cast<std::ptrdiff_t>(begin),
                                           scene.frames().begin() + static_cast<std::ptrdiff_t>(end));
  nlohmann::json frames = page.frames().empty() ? nlohmann::json::array() : to_json(page.build())["frames"];
  for (size_t i = 0; i < frames.size(); ++i) frames[i]["position"] = begin + i;
  return {{"scene_id", scene.id()}, {"total", total}, {"offset", offset}, {"limit", limit}, {"frames", frames}};
}


nlohmann::json to_json(const scene::Scene& scene, const Ranking& ranking) {
  nlohmann::json targets = nlohmann::json::array();
  for (const auto* object : ranking.targets) targets.push_back(target_json(scene, *object));
  nlohmann::json frames = nlohmann::json::array();
  for (size_t r = 0; r < ranking.frames.size(); ++r) {
    const RankedFrame& ranked = ranking.frames[r];
    nlohmann::json frame = frame_ref(scene, ranked.position);
    frame["rank"] = r + 1;
    frame["visible_count"] = ranked.visible_targets;
    frame["score"] = ranked.score;
    frame["visible_targets"] = nlohmann::json::array();
    frame["targets"] = nlohmann::json::array();
    for (size_t i = 0; i < ranked.targets.size(); ++i) {
      nlohmann::json view = to_json(ranked.targets[i]);
      view["object_id"] = ranking.targets[i]->id;
      frame["targets"].push_back(view);
      if (ranked.targets[i].visible) frame["visible_targets"].push_back(ranking.targets[i]->id);
    }
    frames.push_back(frame);
  }
  return {{"scene_id", scene.id()},       {"targets", targets},
          {"params", to_json(ranking.params)}, {"total_frames", scene.frames().size()},
          {"candidate_frames", ranking.candidate_frames}, {"fallback", ranking.fallback},
          {"frames", frames}};
}

nlohmann::json to_json(const scene::Scene& scene, const AppearanceOrder& order) {
  nlohmann::json classes = nlohmann::json::array();
  nlohmann::json ordered = nlohmann::json::array();
  for (const auto& entry : order.classes) {
    nlohmann::json item = {{"class", entry.query}, {"seen", entry.first_position.has_value()}};
    if (entry.first_position) {
      item["rank"] = entry.rank;
      item["tied"] = entry.tied;
      item["first_frame"] = frame_ref(scene, *entry.first_position);
      item["object_id"] = entry.first_object_id;
      item["score"] = entry.first_score;
      ordered.push_back(entry.query);
    } else {
      item["rank"] = nullptr;
    }
    classes.push_back(item);
  }
  return {{"scene_id", scene.id()}, {"order", ordered},     {"classes", classes},
          {"has_ties", order.has_ties}, {"never_seen", order.never_seen}};
}

}  // namespace graft::wire
