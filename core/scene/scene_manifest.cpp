#include "scene/scene_manifest.h"

#include <algorithm>

#include "scene/detections.h"
#include "scene/posed_frames.h"

namespace graft::scene {

namespace fs = std::filesystem;
using json_input::Reader;

bool is_scene_manifest(const nlohmann::json& document) {
  return document.is_object() && document.contains("format") && document["format"] == "graft.manifest/1";
}

ParsedFile read_scene_manifest(const nlohmann::json& document, const fs::path& file, size_t max_lines,
                               const std::function<ParsedFile(const fs::path&)>& read_listed) {
  const Reader root(document);
  root.allow_only({"format", "scenes", "detections", "frames"});
  const fs::path base = file.parent_path();
  ParsedFile parsed;
  // A manifest of detections alone lists no scene files.
  static const nlohmann::json kNoScenes = nlohmann::json::array();
  const Reader scenes = root.has("detections") && !root.has("scenes") ? Reader(kNoScenes, "/scenes") : root.field("scenes");
  for (size_t i = 0; i < scenes.size(); ++i) {
    try {
      ParsedFile one = read_listed(base / scenes.at(i).nonempty_string());
      for (auto& scene : one.scenes) parsed.scenes.push_back(std::move(scene));
      parsed.failures.insert(parsed.failures.end(), one.failures.begin(), one.failures.end());
    } catch (const SceneFormatError& e) {
      parsed.failures.push_back(e.failure());
    }
  }
  if (root.has("detections")) {
    for (const auto& [scene_id, entry] : root.field("detections").members()) {
      try {
        parsed.scenes.push_back(read_detected_scene(entry, scene_id, file, max_lines));
      } catch (const SceneFormatError& e) {
        parsed.failures.push_back(e.failure());
      } catch (const json_input::InputError& e) {
        parsed.failures.push_back(LoadFailure{file.string(), e.where(), e.problem()});
      }
    }
  }
  if (!root.has("frames")) return parsed;
  for (const auto& [scene_id, folder_reader] : root.field("frames").members()) {
    const fs::path folder = base / folder_reader.nonempty_string();
    const std::string& id = scene_id;  // C++17 lambdas cannot capture a structured binding
    auto scene = std::find_if(parsed.scenes.begin(), parsed.scenes.end(),
                              [&](const Scene& s) { return s.id == id; });
    if (scene == parsed.scenes.end()) {
      parsed.failures.push_back(LoadFailure{file.string(), folder_reader.pointer(),
                                            "no scene '" + scene_id + "' in the listed scene files"});
      continue;
    }
    try {
      scene->frames = read_posed_frames(folder, max_lines);
      scene->base_dir = folder;
    } catch (const SceneFormatError& e) {
      // Without its frames the scene would answer differently: it does not load.
      LoadFailure failure = e.failure();
      failure.problem = "frames of scene '" + scene_id + "': " + failure.problem;
      parsed.failures.push_back(failure);
      parsed.scenes.erase(scene);
    }
  }
  return parsed;
}

}  // namespace graft::scene
