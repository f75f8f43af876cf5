// Every scene the server serves, and every change to them while it serves.
//
// Readers take the catalog, an immutable snapshot, through an atomic
// shared_ptr and hold the ScenePtr they need for the whole request: a request
// that started on a version finishes on it, every request that starts after
// a change sees the new version, none sees a mix, and no reader takes a lock.
// Writers (PUT, DELETE, frames, reload) are serialised with each other: each
// builds and checks the new scene completely, then publishes a new catalog.
//
// Versions: each scene id's counter rises with every change and is never
// reused within a run (a deleted id that comes back continues it); the hash
// identifies the content (scene_version.h). A version is freed when the last
// request holding it ends; live_versions() counts the versions still alive.
//
// Ownership: a scene from a configured path belongs to its file, and only a
// reload changes it; a scene created by PUT belongs to the API, and a reload
// leaves it alone. A write on a file's scene is a 409 unless it takes it over
// (it then belongs to the API: a reload no longer touches that id).
//
// With a shared store (live.store "redis", scene_store_redis.h) the API's
// scenes live in the store: a write catches up with the store, is checked
// as above, is committed with a compare-and-set on the state it was built
// on (the store's counter names the version), and is published here only
// then; the notices of other replicas' commits, and a resync every
// live.resync_s, swap their versions in through the same catalog.
#pragma once

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "scene/scene.h"
#include "scene_store_redis.h"
#include "scene_upload.h"

namespace graft::server {

// The config's top-level scene keys, read here: the registry loads them.
struct SceneLoadingSettings {
  // "scenes": files or folders; relative ones are resolved against the
  // config file's folder. Empty: the bundled sample scene (resolve_config).
  std::vector<std::filesystem::path> scenes;
  // "scenes_root": where a configured manifest may reach (scene_manifest.h); empty: its own folder.
  std::filesystem::path scenes_root;
  // "synonyms": alias -> canonical class name, the vocabulary every scene is read with.
  std::map<std::string, std::string> synonyms;
};

// Reads those keys of the config's top level (the sections read the rest).
SceneLoadingSettings read_scene_loading_settings(SettingsSection& root, const std::filesystem::path& config_folder);

enum class SceneOwner { File, Api };
const char* owner_name(SceneOwner owner);  // "file", "api"

struct RegisteredScene {
  scene::ScenePtr scene;  // its version inside
  SceneOwner owner = SceneOwner::File;
  std::filesystem::path file;  // File: the scene file (as found under the configured paths)
  std::shared_ptr<SceneFolder> folder;  // Api: the folder holding its files
};

struct SceneCatalog {
  std::map<std::string, RegisteredScene> scenes;
  std::vector<scene::LoadFailure> failures;  // of the last load or reload of the configured paths
  double load_seconds = 0;                   // of the first load
};

// What a write asks for besides its content.
struct WriteConditions {
  bool take_over = false;  // the scene may belong to a file; it then belongs to the API
  // If-Match: the version the writer last saw ("3-ab12...", or "*": any
  // existing version); another current version is a 412.
  std::optional<std::string> if_match;
};

struct ReloadReport {
  std::vector<std::string> added, replaced, removed, unchanged;
  std::vector<std::string> kept;  // their file failed: the previous version still serves
  std::vector<std::string> skipped;  // listed by a file, but the API owns the id
  std::vector<scene::LoadFailure> failed;
  double seconds = 0;
  nlohmann::json to_json() const;
  std::string summary() const;  // "2 added, 1 replaced, ... in 0.120 s", for the log
};

class SceneRegistry {
 public:
  // Uploads are staged under settings.data_dir; every scene, configured or
  // uploaded, is loaded with settings.store.
  explicit SceneRegistry(UploadSettings settings = {});
  SceneRegistry(const SceneRegistry&) = delete;
  SceneRegistry& operator=(const SceneRegistry&) = delete;
  ~SceneRegistry();

  // Commits the API's scenes to `store` and follows it, from the end of the
  // first load on; call before start_loading. When `required`, the catalog
  // is unavailable (503) until the store has been read once.
  void use_store(std::unique_ptr<RedisSceneStore> store, bool required);
  // The store's status; none without one.
  std::optional<RedisSceneStore::Status> store_status() const;

  // Starts the first load of `paths` on a background thread (once).
  void start_loading(std::vector<std::filesystem::path> paths);

  // nullptr until the first load has finished.
  std::shared_ptr<const SceneCatalog> catalog() const;
  // The catalog; throws Unavailable (503) while the first load runs.
  std::shared_ptr<const SceneCatalog> require_catalog() const;
  // A served scene; throws Unavailable (503) while loading, NotFound (404).
  scene::ScenePtr scene(const std::string& scene_id) const;

  struct Written {
    scene::ScenePtr scene;
    std::optional<scene::SceneVersion> previous;  // none: the id was not served before
  };
  // Stages, checks and publishes an uploaded scene (scene_upload.h) as the
  // API's. Throws what stage_scene throws, Conflict (409) for a file's scene
  // without take_over, VersionMismatch (412), Unavailable while loading.
  Written put(const std::string& scene_id, std::string_view body, bool tar, const WriteConditions& conditions);
  // A new version of an API scene with `upload`'s frames appended: it shares
  // the old version's graph and frames, its visible-frame sets extended to
  // the new frames only, its images stored in the scene's folder, its hash
  // chained from the old one's. Throws NotFound, Conflict (a file's scene),
  // VersionMismatch, TooLarge (live.max_scene_bytes), and
  // BadArgument / InputError for frames that do not follow the scene's.
  Written append_frames(const std::string& scene_id, FramesUpload upload, const WriteConditions& conditions);
  // Stops serving the id; returns the version that was removed. Throws
  // NotFound, Conflict, VersionMismatch, Unavailable as put does.
  scene::SceneVersion remove(const std::string& scene_id, const WriteConditions& conditions);
  // Re-reads the configured paths: changed scenes (by content hash) are
  // replaced, new ones added, ones no longer listed removed; a file that
  // fails keeps its scenes' previous versions serving. Throws Unavailable
  // while the first load runs.
  ReloadReport reload();

  // Versions alive: served, or still held by a request.
  std::size_t live_versions() const { return shared_->live.load(); }

  // At shutdown: true when the first load is still running and was let go
  // (the process must then end without destroying the registry, which it uses).
  bool abandon_loading();

 private:
  // Shared with every published version's deleter, which may run after the
  // registry is gone. (The first load's thread uses the registry itself: a
  // shutdown that abandons it ends the process without destroying it.)
  struct Shared {
    std::shared_ptr<const SceneCatalog> catalog;  // std::atomic_load/store only
    std::mutex failure_mutex;
    std::string failure;  // set when the first load itself threw
    std::atomic<std::size_t> live{0};
  };

  ReloadReport load_paths(bool first);  // with write_mutex_ held
  // `scene` as version `version` of its id, built to be shared.
  scene::ScenePtr publish(const scene::Scene& scene, const scene::SceneVersion& version,
                          std::shared_ptr<SceneFolder> folder);
  std::uint64_t next_counter(const std::string& scene_id);  // with write_mutex_ held
  // The id's current entry (null when absent) after checking If-Match and
  // ownership; throws VersionMismatch or Conflict.
  static const RegisteredScene* writable(const SceneCatalog& catalog, const std::string& scene_id,
                                         const WriteConditions& conditions);
  void store_catalog(std::shared_ptr<const SceneCatalog> next);
  // The scene `current` becomes with `upload`'s frames appended, their
  // images written to `images` (its version is publish's to set).
  scene::Scene appended(const RegisteredScene& current, FramesUpload& upload, const std::filesystem::path& images) const;

  // The shared store's side, with write_mutex_ held. catch_up: the id as
  // the store has it now; follow: the id at `state` (as a notice tells);
  // resync: every id; adopt: a committed state, as the version it names;
  // lost_race: another replica committed first: catch up (or give up).
  void catch_up(const std::string& scene_id);
  void follow(const std::string& scene_id, const std::string& state);
  void follow_record(const std::string& scene_id, RedisSceneStore::Record record);
  void resync();
  scene::SceneVersion adopt(const std::string& scene_id, const std::string& state);
  void lost_race(const std::string& scene_id, const std::string& state, int attempt);

  const UploadSettings settings_;
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
  std::vector<std::filesystem::path> paths_;
  std::mutex write_mutex_;  // one writer at a time; readers never take it
  std::map<std::string, std::uint64_t> last_counter_;  // under write_mutex_
  std::set<std::string> taken_over_;                   // ids a reload must leave alone
  std::unique_ptr<RedisSceneStore> store_;             // none: live.store "local"
  bool store_required_ = false;
  std::atomic<bool> store_loaded_{false};
  std::map<std::string, std::string> followed_;  // under write_mutex_: each id's store state served here
  std::thread loader_;
};

}  // namespace graft::server
