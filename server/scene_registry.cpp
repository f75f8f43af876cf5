#include "scene_registry.h"

#include <cstdio>

#include "common/error.h"

namespace graft::server {

SceneRegistry::~SceneRegistry() {
  if (loader_.joinable()) loader_.join();
}

void SceneRegistry::start_loading(std::vector<std::filesystem::path> paths,
                                  scene::StoreOptions options) {
  if (loader_.joinable()) return;
  loader_ = std::thread([state = state_, paths = std::move(paths), options = std::move(options)] {
    try {
      std::shared_ptr<const scene::SceneStore> store = scene::SceneStore::load(paths, options);
      std::fprintf(stderr, "graft-server: loaded %zu scenes (%zu files failed) in %.3f s\n",
                   store->scenes().size(), store->failures().size(), store->load_seconds());
      for (const auto& failure : store->failures()) {
        std::fprintf(stderr, "graft-server: failed to load %s\n", failure.message().c_str());
      }
      std::atomic_store(&state->store, std::move(store));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "graft-server: scene loading failed: %s\n", e.what());
      std::lock_guard<std::mutex> lock(state->failure_mutex);
      state->failure = e.what();
    }
  });
}

void SceneRegistry::abandon_loading() {
  // A load blocked on a slow file must not hold up shutdown; the process exit
  // ends the thread.
  if (loader_.joinable() && !store()) loader_.detach();
}

std::shared_ptr<const scene::SceneStore> SceneRegistry::store() const {
  return std::atomic_load(&state_->store);
}

std::shared_ptr<const scene::SceneStore> SceneRegistry::require_store() const {
  if (auto loaded = store()) return loaded;
  std::lock_guard<std::mutex> lock(state_->failure_mutex);
  if (!state_->failure.empty())
    throw Error(ErrorKind::Unavailable, "scene loading failed: " + state_->failure);
  throw Error(ErrorKind::Unavailable, "scenes are still loading; retry when GET /ready is 200");
}

scene::ScenePtr SceneRegistry::scene(const std::string& scene_id) const {
  return require_store()->get(scene_id);
}

}  // namespace graft::server
