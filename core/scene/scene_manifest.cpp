#include "scene/scene_manifest.h"

#include <algorithm>

#include "scene/confined_path.h"
#include "scene/detections.h"
#include "scene/posed_frames.h"

namespace graft::scene {

namespace fs = std::filesystem;
using json_input::Reader;

bool is_scene_manifest(const nlohmann::json& document) {
  return document.is_object() && document.contains("format") && document["format"] == "graft.manifest/1";
}

namespace {

// `folder` lies in `root` (both as the file system resolves them).
bool lies_in(const fs::path& folder, const fs::path& root) {
  std::error_code ec;
  const fs::path relative = fs::weakly_canonical(folder, ec).lexically_relative(fs::weakly_canonical(root, ec));
  return !ec && !relative.empty() && *relative.begin() != "..";
}

// A path the manifest names, beneath `root` as the manifest's folder is
// (`base_in_root`); nothing, with the failure listed, when it leaves `root`.
std::optional<fs::path> confined(const Reader& entry, const fs::path& root, const fs::path& base_in_root,
                                 const fs::path& file, std::vector<LoadFailure>& failures) {
  const std::string named = entry.nonempty_string();
  std::optional<std::string> problem = lexical_confinement_problem(named);
  const fs::path in_root = (base_in_root / named).lexically_normal();
  if (!problem) problem = confinement_problem(root, in_root.string());
  if (problem) {
    // The pointer names the entry; the path itself is not repeated (it may be a host path).
    failures.push_back(LoadFailure{file.string(), entry.pointer(), "the path " + *problem});
    return std::nullopt;
  }
  return root / in_root;
}

}  // namespace

fs::path manifest_root(const fs::path& file, const fs::path& scenes_root) {
  const fs::path own = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  return !scenes_root.empty() && lies_in(own, scenes_root) ? scenes_root : own;
}

ParsedFile read_scene_manifest(const nlohmann::json& document, const fs::path& file, const fs::path& root_folder,
                               size_t max_lines, const std::function<ParsedFile(const fs::path&)>& read_listed) {
  const Reader root(document);
  root.allow_only({"format", "scenes", "detections", "frames"});
  std::error_code ec;
  const fs::path base = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const fs::path base_in_root = fs::weakly_canonical(base, ec).lexically_relative(fs::weakly_canonical(root_folder, ec));
  ParsedFile parsed;
  // A manifest of detections alone lists no scene files.
  static const nlohmann::json kNoScenes = nlohmann::json::array();
  const Reader scenes = root.has("detections") && !root.has("scenes") ? Reader(kNoScenes, "/scenes") : root.field("scenes");
  for (size_t i = 0; i < scenes.size(); ++i) {
    const std::optional<fs::path> listed = confined(scenes.at(i), root_folder, base_in_root, file, parsed.failures);
    if (!listed) continue;
    try {
      ParsedFile one = read_listed(*listed);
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
    const std::string& id = scene_id;  // C++17 lambdas cannot capture a structured binding
    auto scene = std::find_if(parsed.scenes.begin(), parsed.scenes.end(),
                              [&](const Scene& s) { return s.id() == id; });
    if (scene == parsed.scenes.end()) {
      parsed.failures.push_back(LoadFailure{file.string(), folder_reader.pointer(),
                                            "no scene '" + scene_id + "' in the listed scene files"});
      continue;
    }
    const std::optional<fs::path> folder = confined(folder_reader, root_folder, base_in_root, file, parsed.failures);
    if (!folder) {
      parsed.scenes.erase(scene);  // without its frames it would answer differently
      continue;
    }
    try {
      SceneBuilder with_frames(*scene);
      with_frames.frames() = read_posed_frames(*folder, max_lines);
      with_frames.base_dir() = *folder;
      *scene = std::move(with_frames).build();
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
