// graft-server: loads the scene graphs and serves the GraFT modules over HTTP.
#include <pthread.h>

#include <atomic>
#include <csignal>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <unistd.h>  // environ

#include "allocator.h"
#include "config.h"
#include "config_overrides.h"
#include "front_door.h"
#include "http_server.h"
#include "router.h"
#include "routes.h"
#include "scene_registry.h"

using namespace graft;
using namespace graft::server;

namespace {

// Blocks SIGINT/SIGTERM (stop) and SIGHUP (reload the scene paths) in every
// thread created afterwards, so only the watcher below receives them and acts
// outside a signal handler.
sigset_t watched_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

}  // namespace

int main(int argc, char** argv) {
  const sigset_t signals = watched_signals();
  std::signal(SIGPIPE, SIG_IGN);  // a client that hangs up must not kill the server

  Config config;
  try {
    const CommandLine command_line = parse_command_line(argc, argv);
    if (command_line.help) {
      std::fputs(usage(), stdout);
      return 0;
    }
    config = resolve_config(command_line, GRAFT_DEFAULT_CONFIG, GRAFT_SAMPLE_DIR, environ);
    if (command_line.print_config) {
      std::printf("%s\n", masked_for_print(config.effective).dump(2).c_str());
      return 0;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "graft-server: %s\n%s", e.what(), usage());
    return 2;
  }

  limit_malloc_arenas(config.malloc_arena_max);
  UploadSettings uploads = config.uploads;
  uploads.store.vocabulary = std::make_shared<scene::ClassVocabulary>(config.scene_loading.synonyms);
  uploads.store.json_limits = config.limits.scene_json;
  uploads.store.scenes_root = config.scene_loading.scenes_root;  // configured manifests; every upload gets its own
  // Objects without visible-frame sets get them from the ego module's gate.
  uploads.store.complete_scene = [params = config.ego](const scene::Scene& scene) {
    return ego::compute_visible_frames(scene, params);
  };
  uploads.extend_scene = [params = config.ego](const scene::Scene& scene, std::size_t first_new) {
    return ego::extend_visible_frames(scene, first_new, params);
  };
  SceneRegistry registry(uploads);
  if (config.scene_store.shared) {
    RedisStoreSettings store = config.scene_store.redis;
    const std::string& password_env = config.scene_store.redis_password_env;
    const char* password = password_env.empty() ? nullptr : std::getenv(password_env.c_str());
    if (password) store.password = password;
    std::fprintf(stderr, "graft-server: live scenes are shared through Redis at %s:%d/%d\n", store.host.c_str(),
                 store.port, store.db);
    registry.use_store(std::make_unique<RedisSceneStore>(std::move(store)), config.scene_store.require_store);
  }
  ServerMetrics metrics;
  const ServerContext context{config, registry, metrics};
  const Catalog catalog(context);
  const Router router(catalog, config.limits.request_json);
  metrics.set_routes(router.patterns());
  std::unique_ptr<FrontDoor> front_door;
  try {
    ApiKeys keys = ApiKeys::load(config.front_door.api_keys_env, config.front_door.api_keys_file);
    ApiKeys admin_keys = ApiKeys::load(config.front_door.admin_keys_env, config.front_door.admin_keys_file);
    const std::string exposure = check_exposure(config.front_door, config.connection.host, keys);
    std::fprintf(stderr, "graft-server: %s\n", exposure.c_str());
    std::fprintf(stderr, "graft-server: %s\n",
                 admin_keys.empty() ? "no admin keys: scene writes and reload are refused (403)"
                                    : (std::to_string(admin_keys.size()) +
                                       " admin key(s) loaded: scenes may be written, stored under " +
                                       uploads.data_dir.string())
                                          .c_str());
    front_door = std::make_unique<FrontDoor>(config.front_door, config.connection, std::move(keys), std::move(admin_keys), router, metrics);
  } catch (const Error& e) {
    std::fprintf(stderr, "graft-server: %s\n", e.what());
    return 2;
  }
  raise_open_file_limit();  // each connection is a descriptor
  HttpServer http(config.connection, worker_pool_size(config), *front_door, metrics);

  int port = 0;
  try {
    port = http.bind();
  } catch (const Error& e) {
    std::fprintf(stderr, "graft-server: %s\n", e.what());
    return 1;
  }
  std::printf("graft-server listening on http://%s:%d\n", config.connection.host.c_str(), port);
  std::fflush(stdout);

  registry.start_loading(config.scene_loading.scenes);

  std::atomic<bool> serving{true};
  std::thread watcher([&http, &registry, &serving, signals] {
    int received = 0;
    while (sigwait(&signals, &received) == 0 && received == SIGHUP && serving) {
      try {
        std::fprintf(stderr, "graft-server: SIGHUP received: %s\n", registry.reload().summary().c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "graft-server: SIGHUP received, no reload: %s\n", e.what());
      }
    }
    if (!serving) return;  // woken by main after run() ended by itself
    std::fprintf(stderr, "graft-server: %s received, shutting down\n",
                 received == SIGINT ? "SIGINT" : "SIGTERM");
    http.stop();  // the drain: run() returns when it is over
  });
  const bool drained = http.run();
  serving = false;
  pthread_kill(watcher.native_handle(), SIGTERM);  // wakes the watcher if no signal came
  watcher.join();
  const bool abandoned = registry.abandon_loading();
  if (!drained) {
    // Their workers still run: end without waiting for (or destroying under) them.
    std::fprintf(stderr, "graft-server: stopped with requests still in flight at server.drain_timeout_s\n");
    std::fflush(stderr);
    std::_Exit(0);
  }
  std::fprintf(stderr, "graft-server: stopped\n");
  // A first load still running uses the registry: end without destroying it.
  if (abandoned) std::_Exit(0);
  return 0;
}
