#include <chrono>
#include <set>

#include "scene/import_support.h"
#include "scene/mp3d_house_import.h"
#include "scene/scene.h"
#include "scene/scene_documents.h"
#include "scene/scene_manifest.h"
#include "scene/spark_dsg_import.h"

namespace graft::scene {
namespace detail {
Scene parse_native(const nlohmann::json& document, const std::filesystem::path& file);
bool looks_like_vsibench(const nlohmann::json& document);
ParsedFile parse_vsibench(const nlohmann::json& document, const std::filesystem::path& file);
}  // namespace detail

namespace {

[[noreturn]] void fail_file(const std::filesystem::path& file, const std::string& problem) {
  throw SceneFormatError(LoadFailure{file.string(), "", problem});
}

}  // namespace

namespace {

ParsedFile parse_any_scenes(const nlohmann::json& document, const std::filesystem::path& file) {
  if (document.is_object() && document.contains("format")) {
    try {
      return ParsedFile{{detail::parse_native(document, file)}, {}};
    } catch (const json_input::InputError& e) {
      throw SceneFormatError(LoadFailure{file.string(), e.where(), e.problem()});
    }
  }
  if (detail::looks_like_vsibench(document)) return detail::parse_vsibench(document, file);
  if (looks_like_spark_dsg(document)) {
    try {
      return ParsedFile{{parse_spark_dsg(document, file)}, {}};
    } catch (const json_input::InputError& e) {
      throw SceneFormatError(LoadFailure{file.string(), e.where(), e.problem()});
    }
  }
  fail_file(file,
            "unknown scene format: expected \"format\": \"graft.scene/1\", VSI-Bench meta or a "
            "Spark-DSG graph");
}

}  // namespace

ParsedFile parse_scenes(const nlohmann::json& document, const std::filesystem::path& file) {
  return parse_any_scenes(document, file);
}

namespace {

// A scene file of any format; a manifest only when `manifest_allowed` (the
// files a manifest lists are never manifests themselves).
ParsedFile read_any_scene_file(const std::filesystem::path& file, const json_input::Limits& limits,
                               const std::filesystem::path& scenes_root, bool manifest_allowed) {
  const std::string contents = detail::read_text_file(file);
  if (looks_like_mp3d_house(contents)) {
    return ParsedFile{{parse_mp3d_house(contents, file, limits.max_array_items)}, {}};
  }
  try {
    const nlohmann::json document = json_input::parse(contents, limits);
    if (!is_scene_manifest(document)) return parse_scenes(document, file);
    if (!manifest_allowed) fail_file(file, "a scene manifest cannot list another manifest");
    return read_scene_manifest(document, file, manifest_root(file, scenes_root), limits.max_array_items,
                               [&](const std::filesystem::path& listed) {
                                 return read_any_scene_file(listed, limits, scenes_root, false);
                               });
  } catch (const json_input::InputError& e) {
    throw SceneFormatError(LoadFailure{file.string(), e.where(), e.problem()});
  }
}

}  // namespace

ParsedFile read_scene_file(const std::filesystem::path& file, const json_input::Limits& limits,
                           const std::filesystem::path& scenes_root) {
  return read_any_scene_file(file, limits, scenes_root, true);
}

std::vector<Scene> load_scene_file(const std::filesystem::path& file, const json_input::Limits& limits) {
  ParsedFile parsed = read_scene_file(file, limits);
  if (!parsed.failures.empty()) throw SceneFormatError(parsed.failures.front());
  return std::move(parsed.scenes);
}

bool is_scene_file_name(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return (ends_with(".json") && !ends_with(".labelspace.json")) || ends_with(".house");
}

std::vector<std::filesystem::path> find_scene_files(const std::vector<std::filesystem::path>& paths,
                                                    std::vector<LoadFailure>& failures) {
  std::vector<std::filesystem::path> files;
  for (const auto& path : paths) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
      std::vector<std::filesystem::path> found;
      for (auto it = std::filesystem::recursive_directory_iterator(path, ec);
           !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        if (it->is_regular_file() && is_scene_file_name(it->path())) found.push_back(it->path());
      }
      std::sort(found.begin(), found.end());  // deterministic order for duplicate-id handling
      files.insert(files.end(), found.begin(), found.end());
    } else if (std::filesystem::is_regular_file(path, ec)) {
      files.push_back(path);
    } else {
      failures.push_back(LoadFailure{path.string(), "", "no such file or folder"});
    }
  }
  return files;
}

namespace {

std::shared_ptr<const ClassVocabulary> vocabulary_of(const StoreOptions& options) {
  return options.vocabulary ? options.vocabulary
                            : std::make_shared<const ClassVocabulary>(ClassVocabulary::with_default_synonyms());
}

}  // namespace

ParsedFile load_ready_scenes(const std::filesystem::path& file, const StoreOptions& options) {
  ParsedFile parsed;
  // Whatever went wrong with the file becomes its failure, never an exception.
  try {
    parsed = read_scene_file(file, options.json_limits, options.scenes_root);
  } catch (const SceneFormatError& e) {
    return ParsedFile{{}, {e.failure()}};
  } catch (const std::exception& e) {
    return ParsedFile{{}, {LoadFailure{file.string(), "", e.what()}}};
  }
  const auto vocabulary = vocabulary_of(options);
  ParsedFile ready{{}, std::move(parsed.failures)};
  for (auto& scene : parsed.scenes) {
    try {
      scene = with_vocabulary(scene, vocabulary);
      if (options.complete_scene) scene = with_visible_frames(scene, options.complete_scene(scene));
    } catch (const std::exception& e) {
      ready.failures.push_back(LoadFailure{file.string(), "", e.what()});
      continue;
    }
    ready.scenes.push_back(std::move(scene));
  }
  return ready;
}

std::shared_ptr<const SceneStore> SceneStore::load(const std::vector<std::filesystem::path>& paths,
                                                   const StoreOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto store = std::make_shared<SceneStore>();
  StoreOptions shared = options;
  shared.vocabulary = vocabulary_of(options);  // one vocabulary for every file
  for (const auto& file : find_scene_files(paths, store->failures_)) {
    ParsedFile parsed = load_ready_scenes(file, shared);
    store->failures_.insert(store->failures_.end(), parsed.failures.begin(), parsed.failures.end());
    for (auto& scene : parsed.scenes) {
      if (store->scenes_.count(scene.id())) {
        store->failures_.push_back(
            LoadFailure{file.string(), "", "duplicate scene id '" + scene.id() + "' (already loaded)"});
        continue;
      }
      std::string id = scene.id();
      store->scenes_.emplace(std::move(id), std::make_shared<const Scene>(std::move(scene)));
    }
  }
  store->load_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return store;
}

ScenePtr SceneStore::find(const std::string& scene_id) const {
  auto it = scenes_.find(scene_id);
  return it == scenes_.end() ? nullptr : it->second;
}

ScenePtr SceneStore::get(const std::string& scene_id) const {
  if (ScenePtr scene = find(scene_id)) return scene;
  throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
}

}  // namespace graft::scene
