// graft-server: loads the scene graphs and serves the GraFT modules over HTTP.
#include <pthread.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <memory>
#include <cstdio>
#include <thread>

#include <unistd.h>  // environ

#include "config.h"
#include "config_overrides.h"
#include "front_door.h"
#include "http_server.h"
#include "routes.h"
#include "scene_registry.h"

using namespace graft;
using namespace graft::server;

namespace {

// Blocks SIGINT/SIGTERM in every thread created afterwards, so only the
// watcher below receives them and can call stop() outside a signal handler.
sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

}  // namespace

int main(int argc, char** argv) {
  const sigset_t signals = shutdown_signals();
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

  SceneRegistry registry;
  ServerMetrics metrics;
  const ServerContext context{config, registry, metrics};
  Router router;
  register_all_routes(router, context);
  metrics.set_routes(router.patterns());
  std::unique_ptr<FrontDoor> front_door;
  try {
    ApiKeys keys = ApiKeys::load(config.http.api_keys_env, config.http.api_keys_file);
    const std::string exposure = check_exposure(config.http, keys);
    front_door = std::make_unique<FrontDoor>(config.http, std::move(keys), router, metrics);
    std::fprintf(stderr, "graft-server: %s\n", exposure.c_str());
  } catch (const Error& e) {
    std::fprintf(stderr, "graft-server: %s\n", e.what());
    return 2;
  }
  HttpServer http(config.http, worker_pool_size(config), *front_door);

  int port = 0;
  try {
    port = http.bind();
  } catch (const Error& e) {
    std::fprintf(stderr, "graft-server: %s\n", e.what());
    return 1;
  }
  std::printf("graft-server listening on http://%s:%d\n", config.http.host.c_str(), port);
  std::fflush(stdout);

  scene::StoreOptions options;
  options.vocabulary = std::make_shared<scene::ClassVocabulary>(config.synonyms);
  options.json_limits = config.limits.scene_json;
  // Objects without visible-frame sets get them from the ego module's gate.
  options.complete_scene = [params = config.ego](scene::Scene& scene) {
    ego::compute_visible_frames(scene, params);
  };
  registry.start_loading(config.scenes, options);

  std::atomic<bool> serving{true};
  std::thread watcher([&http, &serving, signals] {
    int received = 0;
    sigwait(&signals, &received);
    if (!serving) return;  // woken by main after run() ended by itself
    std::fprintf(stderr, "graft-server: %s received, shutting down\n",
                 received == SIGINT ? "SIGINT" : "SIGTERM");
    // httplib ignores stop() until its listener runs, and a signal can come
    // before that: repeat until run() has returned.
    while (serving) {
      http.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const bool listened = http.run();
  serving = false;
  pthread_kill(watcher.native_handle(), SIGTERM);  // wakes the watcher if no signal came
  watcher.join();
  registry.abandon_loading();
  if (!listened) {
    std::fprintf(stderr, "graft-server: the listener failed\n");
    return 1;
  }
  std::fprintf(stderr, "graft-server: stopped\n");
  return 0;
}
