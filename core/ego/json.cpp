// JSON views of rankings and appearance orders, with every score component.
#include "ego/ego.h"

namespace graft::ego {
namespace {

nlohmann::json target_json(const scene::Scene& scene, const scene::ObjectNode& object) {
  return {{"object_id", object.id}, {"class", object.label}, {"label", scene.instance_label(object)}};
}

nlohmann::json frame_ref(const scene::Scene& scene, size_t position) {
  const scene::Frame& frame = scene.frames()[position];
  return {{"index", frame.index}, {"position", position}, {"timestamp", frame.timestamp}, {"image", frame.image_path}};
}

}  // namespace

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
          {"params", ranking.params.to_json()}, {"total_frames", scene.frames().size()},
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

}  // namespace graft::ego
