#include "scene_registry.h"


#include <algorithm>
#include <chrono>
#include <cstdio>

#include "allocator.h"
#include "common/error.h"
#include "scene_version.h"

namespace graft::server {

const char* owner_name(SceneOwner owner) { return owner == SceneOwner::File ? "file" : "api"; }

nlohmann::json ReloadReport::to_json() const {
  nlohmann::json failed_json = nlohmann::json::array();
  for (const auto& failure : failed) failed_json.push_back(failure.to_json());
  return {{"added", added},     {"replaced", replaced}, {"removed", removed}, {"unchanged", unchanged},
          {"kept", kept},       {"skipped", skipped},   {"failed", std::move(failed_json)},
          {"seconds", seconds}};
}

std::string ReloadReport::summary() const {
  char seconds_text[32];
  std::snprintf(seconds_text, sizeof seconds_text, "%.3f", seconds);
  return std::to_string(added.size()) + " added, " + std::to_string(replaced.size()) + " replaced, " +
         std::to_string(removed.size()) + " removed, " + std::to_string(unchanged.size()) + " unchanged, " +
         std::to_string(kept.size()) + " kept, " + std::to_string(skipped.size()) + " skipped, " +
         std::to_string(failed.size()) + " failed in " + seconds_text + " s";
}

SceneRegistry::SceneRegistry(UploadSettings settings) : settings_(std::move(settings)) {}

SceneRegistry::~SceneRegistry() {
  if (loader_.joinable()) loader_.join();
  // Published versions' deleters hold shared_: drop the catalog so they, and
  // the uploads' folders, are freed now instead of never.
  store_catalog(nullptr);
}

void SceneRegistry::start_loading(std::vector<std::filesystem::path> paths) {
  if (loader_.joinable()) return;
  paths_ = std::move(paths);
  loader_ = std::thread([this, shared = shared_] {
    try {
      std::lock_guard<std::mutex> lock(write_mutex_);
      const ReloadReport report = load_paths(true);
      std::fprintf(stderr, "graft-server: loaded %zu scenes (%zu failed) in %.3f s\n", report.added.size(),
                   report.failed.size(), report.seconds);
      for (const auto& failure : report.failed) {
        std::fprintf(stderr, "graft-server: failed to load %s\n", failure.message().c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "graft-server: scene loading failed: %s\n", e.what());
      std::lock_guard<std::mutex> lock(shared->failure_mutex);
      shared->failure = e.what();
    }
  });
}

bool SceneRegistry::abandon_loading() {
  // A load blocked on a slow file must not hold up shutdown; the process exit
  // ends the thread.
  if (!loader_.joinable() || catalog()) return false;
  loader_.detach();
  return true;
}

std::shared_ptr<const SceneCatalog> SceneRegistry::catalog() const { return std::atomic_load(&shared_->catalog); }

std::shared_ptr<const SceneCatalog> SceneRegistry::require_catalog() const {
  if (auto loaded = catalog()) return loaded;
  std::lock_guard<std::mutex> lock(shared_->failure_mutex);
  if (!shared_->failure.empty())
    throw Error(ErrorKind::Unavailable, "scene loading failed: " + shared_->failure);
  throw Error(ErrorKind::Unavailable, "scenes are still loading; retry when GET /ready is 200");
}

scene::ScenePtr SceneRegistry::scene(const std::string& scene_id) const {
  const auto loaded = require_catalog();
  const auto it = loaded->scenes.find(scene_id);
  if (it == loaded->scenes.end()) throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
  return it->second.scene;
}

scene::ScenePtr SceneRegistry::publish(scene::Scene scene, std::shared_ptr<SceneFolder> folder) {
  shared_->live.fetch_add(1);
  // The deleter holds the folder, so its files last as long as a version that reads them.
  return scene::ScenePtr(new scene::Scene(std::move(scene)),
                         [shared = shared_, folder = std::move(folder)](const scene::Scene* done) {
                           const std::size_t nodes = done->objects.size() + done->frames.size();
                           delete done;
                           shared->live.fetch_sub(1);
                           return_freed_memory(nodes);
                         });
}

std::uint64_t SceneRegistry::next_counter(const std::string& scene_id) { return ++last_counter_[scene_id]; }

const RegisteredScene* SceneRegistry::writable(const SceneCatalog& catalog, const std::string& scene_id,
                                               const WriteConditions& conditions) {
  const auto it = catalog.scenes.find(scene_id);
  const RegisteredScene* found = it == catalog.scenes.end() ? nullptr : &it->second;
  if (conditions.if_match) {
    std::string wanted = *conditions.if_match;
    if (wanted.size() >= 2 && wanted.front() == '"' && wanted.back() == '"') wanted = wanted.substr(1, wanted.size() - 2);
    if (!found) {
      throw Error(ErrorKind::PreconditionFailed, "If-Match: scene '" + scene_id + "' does not exist");
    }
    const std::string now = found->scene->version.text();
    if (wanted != "*" && wanted != now) {
      throw Error(ErrorKind::PreconditionFailed,
                  "If-Match: scene '" + scene_id + "' is at version " + now + ", not " + wanted,
                  nlohmann::json{{"scene_version", now}});
    }
  }
  if (found && found->owner == SceneOwner::File && !conditions.take_over) {
    throw Error(ErrorKind::Conflict,
                "scene '" + scene_id + "' belongs to its file (a configured scene path): change the file "
                "and reload, or send take_over=true to make it the API's",
                nlohmann::json{{"owner", "file"}});
  }
  return found;
}

void SceneRegistry::store_catalog(std::shared_ptr<const SceneCatalog> next) {
  std::atomic_store(&shared_->catalog, std::move(next));
}

SceneRegistry::Written SceneRegistry::put(const std::string& scene_id, std::string_view body, bool tar,
                                          const WriteConditions& conditions) {
  check_scene_id(scene_id);
  std::uint64_t counter = 0;
  {
    // Refuse early what the conditions refuse; the upload is then staged
    // without the lock, so a large one never holds up other writers.
    std::lock_guard<std::mutex> lock(write_mutex_);
    writable(*require_catalog(), scene_id, conditions);
    counter = next_counter(scene_id);
  }
  StagedScene staged = stage_scene(scene_id, body, tar, counter, settings_);
  staged.scene.version = {counter, content_hash(staged.scene)};

  std::lock_guard<std::mutex> lock(write_mutex_);
  const auto now = require_catalog();
  const RegisteredScene* previous = writable(*now, scene_id, conditions);  // another writer may have come first
  auto next = std::make_shared<SceneCatalog>(*now);
  std::shared_ptr<SceneFolder> folder = staged.folder;
  Written written{publish(std::move(staged.scene), std::move(staged.folder)), std::nullopt};
  if (previous) written.previous = previous->scene->version;
  if (previous && previous->owner == SceneOwner::File) taken_over_.insert(scene_id);
  next->scenes[scene_id] = RegisteredScene{written.scene, SceneOwner::Api, {}, std::move(folder)};
  store_catalog(std::move(next));
  return written;
}

SceneRegistry::Written SceneRegistry::append_frames(const std::string& scene_id, FramesUpload upload,
                                                    const WriteConditions& conditions) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  const auto now = require_catalog();
  const RegisteredScene* current = writable(*now, scene_id, conditions);
  if (!current) throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
  if (current->owner != SceneOwner::Api || !current->folder) {
    throw Error(ErrorKind::Conflict,
                "frames can be appended to scenes the API owns; scene '" + scene_id +
                    "' belongs to its file: PUT it with take_over=true first",
                nlohmann::json{{"owner", "file"}});
  }
  const scene::Scene& base = *current->scene;
  const std::uintmax_t used = current->folder->bytes();
  if (used + upload.archive.size() > settings_.max_scene_bytes) {
    throw Error(ErrorKind::PayloadTooLarge, "the scene would hold more than " +
                                                std::to_string(settings_.max_scene_bytes) +
                                                " bytes (live.max_scene_bytes; it holds " + std::to_string(used) + ")");
  }
  const std::uint64_t counter = next_counter(scene_id);
  // The images go into a folder of this version's own inside the scene's
  // folder, so no file an older version serves is ever replaced.
  const std::filesystem::path images = base.base_dir / ("appended-v" + std::to_string(counter));
  struct RemoveOnFailure {
    const std::filesystem::path& path;
    bool keep = false;
    ~RemoveOnFailure() {
      std::error_code ignored;
      if (!keep) std::filesystem::remove_all(path, ignored);
    }
  } guard{images};
  store_frame_images(upload, images, base.base_dir, settings_.max_scene_bytes - used);
  const size_t first_new = base.frames.size();
  scene::Scene next_scene = scene::with_frames_appended(base, std::move(upload.frames));
  if (settings_.extend_scene) settings_.extend_scene(next_scene, first_new);
  next_scene.version = {counter, chained_hash(base.version.hash, upload.frames_json)};
  guard.keep = true;

  auto next = std::make_shared<SceneCatalog>(*now);
  Written written{publish(std::move(next_scene), current->folder), base.version};
  next->scenes[scene_id] = RegisteredScene{written.scene, SceneOwner::Api, {}, current->folder};
  store_catalog(std::move(next));
  return written;
}

scene::SceneVersion SceneRegistry::remove(const std::string& scene_id, const WriteConditions& conditions) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  const auto now = require_catalog();
  const RegisteredScene* found = writable(*now, scene_id, conditions);
  if (!found) throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
  const scene::SceneVersion removed = found->scene->version;
  if (found->owner == SceneOwner::File) taken_over_.insert(scene_id);
  auto next = std::make_shared<SceneCatalog>(*now);
  next->scenes.erase(scene_id);
  store_catalog(std::move(next));
  return removed;
}

ReloadReport SceneRegistry::reload() {
  std::lock_guard<std::mutex> lock(write_mutex_);
  require_catalog();
  return load_paths(false);
}

ReloadReport SceneRegistry::load_paths(bool first) {
  const auto start = std::chrono::steady_clock::now();
  const auto before = first ? std::make_shared<const SceneCatalog>() : require_catalog();
  auto next = std::make_shared<SceneCatalog>(*before);
  ReloadReport report;
  const std::vector<std::filesystem::path> files = scene::find_scene_files(paths_, report.failed);
  // A configured file or folder that is absent now (an unmounted volume, a
  // file being replaced) keeps serving what it held: only a path taken out
  // of the configuration, or a file gone from a folder still there, removes.
  std::vector<std::filesystem::path> absent;
  for (const auto& path : paths_) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) absent.push_back(path.lexically_normal());
  }
  const auto under_absent_path = [&](const std::filesystem::path& file) {
    const std::filesystem::path normal = file.lexically_normal();
    return std::any_of(absent.begin(), absent.end(), [&](const std::filesystem::path& path) {
      const auto relative = normal.lexically_relative(path);
      return !relative.empty() && *relative.begin() != "..";
    });
  };
  std::set<std::string> seen;
  std::set<std::filesystem::path> failed_files;
  for (const auto& file : files) {
    scene::ParsedFile parsed = scene::load_ready_scenes(file, settings_.store);
    if (!parsed.failures.empty()) failed_files.insert(file);
    report.failed.insert(report.failed.end(), parsed.failures.begin(), parsed.failures.end());
    for (auto& loaded : parsed.scenes) {
      const std::string id = loaded.id;
      const auto existing = next->scenes.find(id);
      if (taken_over_.count(id) || (existing != next->scenes.end() && existing->second.owner == SceneOwner::Api)) {
        report.skipped.push_back(id);
        continue;
      }
      if (!seen.insert(id).second) {
        report.failed.push_back(scene::LoadFailure{file.string(), "", "duplicate scene id '" + id + "' (already loaded)"});
        continue;
      }
      std::string hash = content_hash(loaded);
      if (existing != next->scenes.end() && existing->second.scene->version.hash == hash) {
        existing->second.file = file;
        report.unchanged.push_back(id);
        continue;
      }
      (existing != next->scenes.end() ? report.replaced : report.added).push_back(id);
      loaded.version = {next_counter(id), std::move(hash)};
      next->scenes[id] = RegisteredScene{publish(std::move(loaded), nullptr), SceneOwner::File, file, nullptr};
    }
  }
  for (auto it = next->scenes.begin(); it != next->scenes.end();) {
    const RegisteredScene& entry = it->second;
    if (entry.owner != SceneOwner::File || seen.count(it->first)) {
      ++it;
    } else if (failed_files.count(entry.file) || under_absent_path(entry.file)) {
      report.kept.push_back(it->first);
      ++it;
    } else {
      report.removed.push_back(it->first);
      it = next->scenes.erase(it);
    }
  }
  next->failures = report.failed;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (first) next->load_seconds = report.seconds;
  store_catalog(std::move(next));
  return report;
}

}  // namespace graft::server
