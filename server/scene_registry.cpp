#include "scene_registry.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "allocator.h"
#include "common/error.h"
#include "scene_version.h"
#include "wire/wire.h"

namespace graft::server {

namespace {

// Writes that lose to other replicas' commits this often in a row give up.
constexpr int kCommitAttempts = 8;

scene::SceneVersion parse_version(const std::string& text) {
  const auto dash = text.find('-');
  return {std::stoull(text.substr(0, dash)), text.substr(dash + 1)};
}

// What the store holds for an entry: the version of a scene it owns, none
// ("") for a file's scene.
std::string stored_state(const RegisteredScene* entry) {
  return entry && entry->owner == SceneOwner::Api ? entry->scene->version().text() : "";
}

// What the store's counter must exceed: the version replaced, maybe a file's.
std::uint64_t counter_floor(const RegisteredScene* entry) { return entry ? entry->scene->version().counter : 0; }

struct RemoveOnFailure {
  const std::filesystem::path& path;
  bool keep = false;
  ~RemoveOnFailure() {
    std::error_code ignored;
    if (!keep) std::filesystem::remove_all(path, ignored);
  }
};

}  // namespace

SceneLoadingSettings read_scene_loading_settings(SettingsSection& root, const std::filesystem::path& config_folder) {
  SceneLoadingSettings s;
  for (const std::filesystem::path& p : root.paths("scenes")) s.scenes.push_back(config_relative(p, config_folder));
  s.scenes_root = config_relative(root.text_or_empty("scenes_root"), config_folder);
  s.synonyms = root.string_map("synonyms");
  return s;
}

const char* owner_name(SceneOwner owner) { return owner == SceneOwner::File ? "file" : "api"; }

nlohmann::json ReloadReport::to_json() const {
  nlohmann::json failed_json = nlohmann::json::array();
  for (const auto& failure : failed) failed_json.push_back(wire::to_json(failure));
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
  store_.reset();  // stops following before what it follows into goes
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
      if (store_) {
        store_->follow({[this](const std::string& id, const std::string& state) {
                          std::lock_guard<std::mutex> follow_lock(write_mutex_);
                          follow(id, state);
                        },
                        [this] {
                          std::lock_guard<std::mutex> follow_lock(write_mutex_);
                          resync();
                        }});
      }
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

void SceneRegistry::use_store(std::unique_ptr<RedisSceneStore> store, bool required) {
  store_ = std::move(store);
  store_required_ = required;
}

std::optional<RedisSceneStore::Status> SceneRegistry::store_status() const {
  if (!store_) return std::nullopt;
  return store_->status();
}

std::shared_ptr<const SceneCatalog> SceneRegistry::require_catalog() const {
  if (store_required_ && !store_loaded_) {
    throw Error(ErrorKind::Unavailable, "scenes are still loading from the scene store (live.store redis" +
                                            (store_->status().error.empty() ? std::string(")")
                                                                            : "; " + store_->status().error + ")") +
                                            "; retry when GET /ready is 200");
  }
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

scene::ScenePtr SceneRegistry::publish(const scene::Scene& scene, const scene::SceneVersion& version,
                                       std::shared_ptr<SceneFolder> folder) {
  scene::SceneBuilder versioned(scene);
  versioned.version() = version;
  auto published = std::make_unique<scene::Scene>(std::move(versioned).build());
  shared_->live.fetch_add(1);
  // The deleter holds the folder, so its files last as long as a version that reads them.
  return scene::ScenePtr(published.release(),
                         [shared = shared_, folder = std::move(folder)](const scene::Scene* done) {
                           const std::size_t nodes = done->objects().size() + done->frames().size();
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
      throw Error(ErrorKind::VersionMismatch, "If-Match: scene '" + scene_id + "' does not exist");
    }
    const std::string now = found->scene->version().text();
    if (wanted != "*" && wanted != now) {
      throw Error(ErrorKind::VersionMismatch,
                  "If-Match: scene '" + scene_id + "' is at version " + now + ", not " + wanted,
                  Details{{"scene_version", now}});
    }
  }
  if (found && found->owner == SceneOwner::File && !conditions.take_over) {
    throw Error(ErrorKind::Conflict,
                "scene '" + scene_id + "' belongs to its file (a configured scene path): change the file "
                "and reload, or send take_over=true to make it the API's",
                Details{{"owner", "file"}});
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
    require_catalog();
    catch_up(scene_id);
    writable(*require_catalog(), scene_id, conditions);
    counter = next_counter(scene_id);
  }
  StagedScene staged = stage_scene(scene_id, body, tar, counter, settings_);
  const std::string hash = content_hash(staged.scene);
  scene::SceneVersion version;

  std::lock_guard<std::mutex> lock(write_mutex_);
  std::shared_ptr<const SceneCatalog> now;
  const RegisteredScene* previous = nullptr;
  for (int attempt = 1;; ++attempt) {
    now = require_catalog();
    previous = writable(*now, scene_id, conditions);  // another writer may have come first
    if (!store_) {
      version = {counter, hash};
      break;
    }
    const RedisSceneStore::Commit committed = store_->commit(RedisSceneStore::Op::Put, scene_id, stored_state(previous),
                                                             counter_floor(previous), hash, body, tar);
    if (committed.done) {
      version = adopt(scene_id, committed.state);
      break;
    }
    lost_race(scene_id, committed.state, attempt);
  }
  auto next = std::make_shared<SceneCatalog>(*now);
  std::shared_ptr<SceneFolder> folder = staged.folder;
  Written written{publish(staged.scene, version, std::move(staged.folder)), std::nullopt};
  if (previous) written.previous = previous->scene->version();
  if (previous && previous->owner == SceneOwner::File) taken_over_.insert(scene_id);
  next->scenes[scene_id] = RegisteredScene{written.scene, SceneOwner::Api, {}, std::move(folder)};
  store_catalog(std::move(next));
  return written;
}

scene::Scene SceneRegistry::appended(const RegisteredScene& current, FramesUpload& upload,
                                    const std::filesystem::path& images) const {
  const scene::Scene& base = *current.scene;
  const std::uintmax_t used = current.folder->bytes();
  if (used + upload.archive.size() > settings_.max_scene_bytes) {
    throw Error(ErrorKind::TooLarge, "the scene would hold more than " +
                                                std::to_string(settings_.max_scene_bytes) +
                                                " bytes (live.max_scene_bytes; it holds " + std::to_string(used) + ")");
  }
  store_frame_images(upload, images, base.base_dir(), settings_.max_scene_bytes - used);
  const size_t first_new = base.frames().size();
  scene::Scene next_scene = scene::with_frames_appended(base, std::move(upload.frames));
  if (!settings_.extend_scene) return next_scene;
  return scene::with_visible_frames(next_scene, settings_.extend_scene(next_scene, first_new));
}

SceneRegistry::Written SceneRegistry::append_frames(const std::string& scene_id, FramesUpload upload,
                                                    const WriteConditions& conditions) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  require_catalog();
  catch_up(scene_id);
  for (int attempt = 1;; ++attempt) {
    const auto now = require_catalog();
    const RegisteredScene* current = writable(*now, scene_id, conditions);
    if (!current) throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
    if (current->owner != SceneOwner::Api || !current->folder) {
      throw Error(ErrorKind::Conflict,
                  "frames can be appended to scenes the API owns; scene '" + scene_id +
                      "' belongs to its file: PUT it with take_over=true first",
                  Details{{"owner", "file"}});
    }
    const std::uint64_t counter = next_counter(scene_id);
    // The images go into a folder of this version's own inside the scene's
    // folder, so no file an older version serves is ever replaced.
    const std::filesystem::path images = current->scene->base_dir() / ("appended-v" + std::to_string(counter));
    RemoveOnFailure guard{images};
    FramesUpload attempt_upload = upload;  // a lost race builds again from the winner's version
    const scene::Scene next_scene = appended(*current, attempt_upload, images);
    scene::SceneVersion version{counter, chained_hash(current->scene->version().hash, attempt_upload.frames_json)};
    if (store_) {
      // The store keeps the frames as a body read_frames_upload reads back.
      const std::string body = upload.archive.empty() ? "{\"frames\":" + upload.frames_json + "}" : std::string();
      const RedisSceneStore::Commit committed =
          store_->commit(RedisSceneStore::Op::Append, scene_id, current->scene->version().text(), counter_floor(current),
                         version.hash, upload.archive.empty() ? std::string_view(body) : upload.archive,
                         !upload.archive.empty());
      if (!committed.done) {
        lost_race(scene_id, committed.state, attempt);
        continue;
      }
      version = adopt(scene_id, committed.state);
    }
    guard.keep = true;
    auto next = std::make_shared<SceneCatalog>(*now);
    Written written{publish(next_scene, version, current->folder), current->scene->version()};
    next->scenes[scene_id] = RegisteredScene{written.scene, SceneOwner::Api, {}, current->folder};
    store_catalog(std::move(next));
    return written;
  }
}

scene::SceneVersion SceneRegistry::remove(const std::string& scene_id, const WriteConditions& conditions) {
  std::lock_guard<std::mutex> lock(write_mutex_);
  require_catalog();
  catch_up(scene_id);
  std::shared_ptr<const SceneCatalog> now;
  const RegisteredScene* found = nullptr;
  for (int attempt = 1;; ++attempt) {
    now = require_catalog();
    found = writable(*now, scene_id, conditions);
    if (!found) throw Error(ErrorKind::NotFound, "scene '" + scene_id + "' is not loaded");
    if (!store_) break;
    const RedisSceneStore::Commit committed =
        store_->commit(RedisSceneStore::Op::Remove, scene_id, stored_state(found), counter_floor(found), "", "", false);
    if (committed.done) {
      followed_[scene_id] = committed.state;
      break;
    }
    lost_race(scene_id, committed.state, attempt);
  }
  const scene::SceneVersion removed = found->scene->version();
  // The store's tombstone hides a file's scene on every replica; here too.
  if (found->owner == SceneOwner::File || store_) taken_over_.insert(scene_id);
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
      const std::string id = loaded.id();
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
      if (existing != next->scenes.end() && existing->second.scene->version().hash == hash) {
        existing->second.file = file;
        report.unchanged.push_back(id);
        continue;
      }
      (existing != next->scenes.end() ? report.replaced : report.added).push_back(id);
      next->scenes[id] = RegisteredScene{publish(loaded, {next_counter(id), std::move(hash)}, nullptr), SceneOwner::File, file, nullptr};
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

void SceneRegistry::catch_up(const std::string& scene_id) {
  if (store_) follow(scene_id, store_->state_of(scene_id));
}

void SceneRegistry::follow(const std::string& scene_id, const std::string& state) {
  const auto followed = followed_.find(scene_id);
  if ((followed == followed_.end() ? std::string() : followed->second) == state) return;
  follow_record(scene_id, store_->fetch(scene_id));
}

void SceneRegistry::follow_record(const std::string& scene_id, RedisSceneStore::Record record) {
  const auto now = catalog();
  const auto it = now->scenes.find(scene_id);
  const RegisteredScene* local = it == now->scenes.end() ? nullptr : &it->second;
  if (record.parts.empty()) {
    // Deleted by the API (a file's scene too), or unknown to the store
    // (then only the API's scene goes).
    const bool deleted = record.state == RedisSceneStore::kDeleted;
    if (deleted) taken_over_.insert(scene_id);
    if (local && (deleted || local->owner == SceneOwner::Api)) {
      auto next = std::make_shared<SceneCatalog>(*now);
      next->scenes.erase(scene_id);
      store_catalog(std::move(next));
      std::fprintf(stderr, "graft-server: scene '%s' deleted by another replica: version %s\n", scene_id.c_str(),
                   local->scene->version().text().c_str());
    }
    followed_[scene_id] = record.state;
    return;
  }
  try {
    // Build on the version served here when the store's parts continue it
    // (appended frames), else from the first part.
    std::size_t first = 0;
    std::optional<RegisteredScene> built;
    for (std::size_t i = record.parts.size(); i-- > 0;) {
      if (local && local->owner == SceneOwner::Api && local->folder && record.parts[i].version == local->scene->version().text()) {
        built = *local;
        first = i + 1;
        break;
      }
    }
    for (std::size_t i = first; i < record.parts.size(); ++i) {
      const RedisSceneStore::Part& part = record.parts[i];
      scene::Scene next_scene;
      std::shared_ptr<SceneFolder> folder;
      if (i == 0) {
        StagedScene staged = stage_scene(scene_id, part.body, part.tar, next_counter(scene_id), settings_);
        next_scene = std::move(staged.scene);
        folder = std::move(staged.folder);
      } else {
        if (!built) throw Error(ErrorKind::Internal, "frames stored without their scene");
        FramesUpload upload = read_frames_upload(part.body, part.tar, settings_.store.json_limits);
        const std::filesystem::path images =
            built->scene->base_dir() / ("appended-v" + std::to_string(next_counter(scene_id)));
        RemoveOnFailure guard{images};
        next_scene = appended(*built, upload, images);
        guard.keep = true;
        folder = built->folder;
      }
      const scene::SceneVersion version = parse_version(part.version);
      last_counter_[scene_id] = std::max(last_counter_[scene_id], version.counter);
      built = RegisteredScene{publish(next_scene, version, folder), SceneOwner::Api, {}, folder};
    }
    if (first < record.parts.size()) {
      if (local && local->owner == SceneOwner::File) taken_over_.insert(scene_id);
      auto next = std::make_shared<SceneCatalog>(*now);
      next->scenes[scene_id] = std::move(*built);
      store_catalog(std::move(next));
      std::fprintf(stderr, "graft-server: scene '%s' followed from the store: version %s -> %s\n", scene_id.c_str(),
                   local ? local->scene->version().text().c_str() : "none", record.parts.back().version.c_str());
    }
    followed_[scene_id] = record.parts.back().version;
  } catch (const Error& e) {
    if (e.kind() == ErrorKind::StoreUnavailable) throw;
    // Kept as it was; the next resync tries again.
    std::fprintf(stderr, "graft-server: scene '%s' at %s in the store cannot be served here: %s\n", scene_id.c_str(),
                 record.state.c_str(), e.message().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "graft-server: scene '%s' at %s in the store cannot be served here: %s\n", scene_id.c_str(),
                 record.state.c_str(), e.what());
  }
}

void SceneRegistry::resync() {
  std::map<std::string, std::string> states = store_->states();
  for (const auto& [id, state] : followed_) states.emplace(id, "");  // gone from the store (flushed)
  for (const auto& [id, state] : states) follow(id, state);
  store_loaded_ = true;
}

scene::SceneVersion SceneRegistry::adopt(const std::string& scene_id, const std::string& state) {
  followed_[scene_id] = state;
  const scene::SceneVersion version = parse_version(state);
  last_counter_[scene_id] = std::max(last_counter_[scene_id], version.counter);
  return version;
}

void SceneRegistry::lost_race(const std::string& scene_id, const std::string& state, int attempt) {
  if (attempt >= kCommitAttempts) {
    throw Error(ErrorKind::StoreUnavailable,
                "scene '" + scene_id + "' changed on other replicas during " + std::to_string(kCommitAttempts) +
                    " attempts to write it; retry",
                Details{{"retry_after_s", 1}});
  }
  follow(scene_id, state);
}

}  // namespace graft::server
