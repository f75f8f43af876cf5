#include "route_fuzzing.h"

#include <chrono>
#include <memory>
#include <thread>

#include "ego/ego.h"
#include "fuzz_support.h"
#include "router.h"
#include "routes.h"

namespace graft::fuzz {
namespace {

using namespace graft::server;

// Built once per process: config/graft.json with no model, the sample scene
// loaded (waited for), every route registered.
struct Server {
  Config config;
  std::unique_ptr<SceneRegistry> registry;
  ServerMetrics metrics;
  std::unique_ptr<ServerContext> context;
  std::unique_ptr<Catalog> catalog;
  std::unique_ptr<Router> router;

  Server() {
    config = load_config(GRAFT_DEFAULT_CONFIG);
    config.model.client.base_url.clear();  // backbone "mllm" and routing "model" become 400s
    config.scene_loading.scenes = {GRAFT_SAMPLE_DIR};
    UploadSettings uploads;
    uploads.data_dir = std::filesystem::temp_directory_path() / "graft-fuzz-scenes";
    uploads.max_scene_bytes = config.uploads.max_scene_bytes;
    uploads.store.vocabulary = std::make_shared<scene::ClassVocabulary>(config.scene_loading.synonyms);
    uploads.store.complete_scene = [params = config.ego](const scene::Scene& s) { return ego::compute_visible_frames(s, params); };
    registry = std::make_unique<SceneRegistry>(uploads);
    context = std::make_unique<ServerContext>(ServerContext{config, *registry, metrics});
    catalog = std::make_unique<Catalog>(*context);
    router = std::make_unique<Router>(*catalog, config.limits.request_json);
    registry->start_loading(config.scene_loading.scenes);
    for (int waited = 0; !registry->catalog(); ++waited) {
      if (waited > 6000) fail("the sample scene did not load within 60 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (registry->catalog()->scenes.empty()) fail("the sample scene failed to load");
  }
};

const Server& server() {
  static const Server* instance = new Server();  // never destroyed: the loader thread may outlive main
  return *instance;
}

// "a=1&b=2" into the request's query parameters (no percent-decoding: the
// router sees parameters already decoded by httplib).
void add_query(httplib::Request& request, std::string_view query) {
  while (!query.empty()) {
    const size_t end = std::min(query.find('&'), query.size());
    const std::string_view pair = query.substr(0, end);
    const size_t eq = pair.find('=');
    if (eq == std::string_view::npos) request.params.emplace(std::string(pair), "");
    else request.params.emplace(std::string(pair.substr(0, eq)), std::string(pair.substr(eq + 1)));
    query.remove_prefix(std::min(end + 1, query.size()));
  }
}

// `pattern`: the route pattern the router matched ("" for none): "mcp" and
// "/mcp" both reach the /mcp route, so the route, not the path, says which
// error shape applies.
void check_response(const httplib::Request& request, const std::string& pattern, const httplib::Response& res) {
  const std::string what = request.method + " " + request.path + " -> " + std::to_string(res.status);
  if (res.status < 200 || res.status > 599) fail(what + ": no status set");
  if (res.status == 500) fail(what + ": " + res.body);
  const std::string type = res.get_header_value("Content-Type");
  if (type == "image/png") {
    if (res.status != 200 || res.body.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) fail(what + ": not a PNG");
    return;
  }
  if (type != "application/json") {
    if (res.status >= 400) fail(what + ": an error that is not JSON (" + type + ")");
    return;
  }
  nlohmann::json body;
  try {
    body = nlohmann::json::parse(res.body);
  } catch (const nlohmann::json::exception& e) {
    fail(what + ": body is not JSON: " + e.what());
  }
  if (res.status < 400) return;
  // /mcp refuses in JSON-RPC's own error shape (its transport says so).
  if (pattern == "/mcp" && body.is_object() && body.value("jsonrpc", "") == "2.0" && body.contains("error") &&
      body["error"].is_object() && body["error"]["code"].is_number_integer() && body["error"]["message"].is_string())
    return;
  const nlohmann::json* error = body.is_object() && body.contains("error") ? &body["error"] : nullptr;
  if (!error || !error->is_object() || error->value("code", 0) != res.status ||
      !(*error)["type"].is_string() || !(*error)["message"].is_string())
    fail(what + ": not the error shape: " + res.body);
}

}  // namespace

int fuzz_routes(const std::vector<RouteTemplate>& routes, const uint8_t* data, size_t size) {
  const Server& s = server();
  if (size < 2 || routes.empty()) return 0;
  const RouteTemplate& route = routes[static_cast<uint8_t>(data[0] - 'a') % routes.size()];
  const uint8_t flags = static_cast<uint8_t>(data[1] - '0');
  std::string_view rest(reinterpret_cast<const char*>(data + 2), size - 2);

  httplib::Request request;
  request.method = route.method;
  if (flags & 2) request.method = route.method == "GET" ? "POST" : "GET";
  request.path = route.path;
  if (const size_t slot = request.path.find("{}"); slot != std::string::npos) {
    const size_t end = std::min(rest.find('\n'), rest.size());
    request.path.replace(slot, 2, std::string(rest.substr(0, end)));
    rest.remove_prefix(std::min(end + 1, rest.size()));
  }
  if (flags & 1) request.set_header("Accept", "image/png");
  if (route.method == "GET") {
    add_query(request, rest);
  } else {
    request.body = std::string(rest);
    request.set_header("Content-Type", "application/json");
  }
  httplib::Response res;
  const Router::Match match = s.router->match(request.method, request.path);
  s.router->dispatch(match, request, res);
  if (res.status == -1) res.status = 200;  // what httplib sends for a handler that set no status
  static const std::string kNoPattern;
  check_response(request, match.pattern >= 0 ? s.router->patterns()[static_cast<size_t>(match.pattern)] : kNoPattern,
                 res);
  return 0;
}

}  // namespace graft::fuzz
