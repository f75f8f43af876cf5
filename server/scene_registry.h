// Holds the SceneStore and loads it in the background, so the port opens at
// once and /health answers while a large scene set is still being read.
// Requests get the store through an atomic shared_ptr: a future reload builds
// a new store and swaps it in without locking readers.
#pragma once

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "scene/scene.h"

namespace graft::server {

class SceneRegistry {
 public:
  SceneRegistry() = default;
  SceneRegistry(const SceneRegistry&) = delete;
  SceneRegistry& operator=(const SceneRegistry&) = delete;
  ~SceneRegistry();

  // Starts loading `paths` on a background thread (once).
  void start_loading(std::vector<std::filesystem::path> paths, scene::StoreOptions options);

  // nullptr while loading (or when loading failed as a whole).
  std::shared_ptr<const scene::SceneStore> store() const;
  // The store; throws Unavailable (503) while loading or after a failed load.
  std::shared_ptr<const scene::SceneStore> require_store() const;
  // A loaded scene; throws Unavailable (503) while loading, NotFound (404).
  scene::ScenePtr scene(const std::string& scene_id) const;

  // Stops waiting for a load that is still running at shutdown.
  void abandon_loading();

 private:
  // Shared with the loader thread, so a thread abandoned at shutdown never
  // writes into a destroyed registry.
  struct State {
    std::shared_ptr<const scene::SceneStore> store;  // std::atomic_load/store only
    std::mutex failure_mutex;
    std::string failure;  // set when SceneStore::load itself threw
  };
  std::shared_ptr<State> state_ = std::make_shared<State>();
  std::thread loader_;
};

}  // namespace graft::server
