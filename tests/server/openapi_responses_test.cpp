// Spec and server cannot drift: real replies of the real graft-server binary
// (with the real mock model behind /v1/answer) to every operation - successes,
// PNG replies and every error the test can provoke, each with the one status
// it must answer - are recorded and checked against openapi/openapi.yaml by
// openapi/check_responses.mjs (ajv in JSON Schema 2020-12 mode, as OpenAPI 3.1
// requires). Without node or the pinned
// packages (`npm ci --prefix openapi`) the test skips, and fails under CI=true.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include "catalog_json.h"
#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "node_tooling.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kOpenApiDir = GRAFT_OPENAPI_DIR;
const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  out.reserve(bytes.size() * 2);
  for (unsigned char c : bytes) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 15]);
  }
  return out;
}

bool is_json_type(const std::string& content_type) {
  const std::string type = content_type.substr(0, content_type.find(';'));
  return type == "application/json" || (type.size() > 5 && type.substr(type.size() - 5) == "+json");
}

// Records every exchange in the form check_responses.mjs reads, each with the
// one status it must answer (the checker also requires that one documented).
class Recorder {
 public:
  explicit Recorder(int port) : client_("127.0.0.1", port) { client_.set_read_timeout(30, 0); }

  void send(int expected, const std::string& method, const std::string& path, const std::string& body = "",
            httplib::Headers headers = {}, const std::string& content_type = "application/json") {
    httplib::Result result = [&] {
      if (method == "GET") return client_.Get(path.c_str(), headers);
      if (method == "HEAD") return client_.Head(path.c_str(), headers);
      if (method == "POST") return client_.Post(path.c_str(), headers, body, content_type.c_str());
      if (method == "PUT") return client_.Put(path.c_str(), headers, body, content_type.c_str());
      if (method == "DELETE") return client_.Delete(path.c_str(), headers);
      if (method == "OPTIONS") return client_.Options(path.c_str(), headers);
      throw std::invalid_argument("unsupported method " + method);
    }();
    ASSERT_TRUE(result) << method << " " << path << ": no HTTP reply (" << httplib::to_string(result.error()) << ")";
    json exchange = {{"method", method},
                     {"path", path},
                     {"status", result->status},
                     {"expected_status", expected},
                     {"content_type", result->get_header_value("Content-Type")},
                     {"headers", json::object()}};
    for (const auto& [name, value] : result->headers) {
      std::string lower = name;
      for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      exchange["headers"][lower] = value;
    }
    if (is_json_type(result->get_header_value("Content-Type"))) {
      exchange["body"] = result->body;
    } else {
      exchange["body_hex"] = hex(result->body);
    }
    statuses_.insert(result->status);
    exchanges_.push_back(std::move(exchange));
  }
  void post(int expected, const std::string& path, const json& body, httplib::Headers headers = {}) {
    send(expected, "POST", path, body.dump(), std::move(headers));
  }

  // Each exchange answered the status it expects (check_responses.mjs says
  // so too; this names the exchange when node is not what fails).
  void expect_statuses() const {
    for (const json& exchange : exchanges_) {
      EXPECT_EQ(exchange["status"], exchange["expected_status"]) << exchange["method"] << " " << exchange["path"] << ": "
                                                                 << exchange.value("body", "").substr(0, 300);
    }
  }
  const json& exchanges() const { return exchanges_; }
  const std::set<int>& statuses() const { return statuses_; }

 private:
  httplib::Client client_;
  json exchanges_ = json::array();
  std::set<int> statuses_;
};

// Runs the checker (`partial`: without requiring a 2xx of every operation)
// with the catalog the server built from `config`; returns its exit status
// and what it printed.
int check(const fs::path& exchanges_file, bool partial, const fs::path& config, std::string& output) {
  const fs::path catalog_file = exchanges_file.parent_path() / "catalog.json";
  std::ofstream(catalog_file) << catalog_json(InProcessCatalog(config).catalog()).dump(1);
  return run_node((kOpenApiDir / "check_responses.mjs").string() + (partial ? " --partial" : "") + " --catalog " +
                      catalog_file.string() + " " + (kOpenApiDir / "openapi.yaml").string() + " " +
                      exchanges_file.string(),
                  output);
}

// A scene whose frame images are a missing file and a path out of its folder.
json tricky_frames_scene() {
  json scene = studio_scene();
  scene["scene_id"] = "tricky";
  const json frame = {{"timestamp", 0.0},
                      {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {0, -2, 1.2}}}},
                      {"intrinsics", {{"fx", 300}, {"fy", 300}, {"cx", 160}, {"cy", 120}, {"width", 320}, {"height", 240}}}};
  scene["frames"] = json::array();
  json missing = frame;
  missing["index"] = 0;
  missing["image"] = "frames/missing.png";
  json outside = frame;
  outside["index"] = 1;
  outside["timestamp"] = 1.0;
  outside["image"] = "../secret.png";
  scene["frames"].push_back(missing);
  scene["frames"].push_back(outside);
  return scene;
}

// Every operation: each success form, each error the route documents.
void exercise_every_operation(Recorder& r, mock_model::MockProcess& mock) {
  const std::string s = "/v1/scenes/apartment";
  r.send(200, "GET", "/health");
  r.send(200, "HEAD", "/health");
  r.send(405, "POST", "/health", "{}");
  r.send(200, "GET", "/ready");
  r.send(405, "DELETE", "/ready");
  r.send(200, "GET", "/v1/scenes");
  r.send(405, "PUT", "/v1/scenes", "{}");
  r.send(200, "GET", s);
  r.send(200, "GET", "/v1/scenes/scene0999_00");
  r.send(404, "GET", "/v1/scenes/nope");
  r.send(405, "POST", s, "{}");
  r.send(200, "GET", s + "/graph");
  r.send(200, "GET", "/v1/scenes/scene0999_00/graph");
  r.send(404, "GET", "/v1/scenes/nope/graph");
  r.send(405, "DELETE", s + "/graph");
  r.send(200, "GET", "/v1/tools");
  r.send(405, "POST", "/v1/tools", "{}");

  // The tools, and the refusals every POST route shares.
  r.send(200, "POST", s + "/tools/count");  // an empty body counts every class
  r.post(200, s + "/tools/count", {{"class", "chair"}});
  r.post(404, s + "/tools/count", {{"class", "unicorn"}});
  r.post(400, s + "/tools/count", {{"class", 3}});
  r.send(400, "POST", s + "/tools/count", "{\"class\": ");
  r.post(200, s + "/tools/size", {{"class", "sofa"}});
  r.post(400, s + "/tools/size", {{"class", "chair"}});  // several instances
  r.post(400, s + "/tools/size", json::object());
  r.post(200, s + "/tools/distance", {{"class_a", "sofa"}, {"class_b", "tv"}});
  r.post(400, s + "/tools/distance", {{"class_a", "sofa"}});
  r.post(200, s + "/tools/proximity", {{"anchor", "sofa"}, {"candidates", {"tv", "stove", "bed"}}});
  r.post(400, s + "/tools/proximity", {{"anchor", "sofa"}, {"candidates", json::array()}});
  r.post(200, s + "/tools/room", json::object());
  r.post(200, s + "/tools/room", {{"room_id", "living_room"}});
  r.post(404, s + "/tools/room", {{"room_id", "attic"}});
  r.post(400, s + "/tools/room", {{"room_id", "attic"}, {"extra", 1}});

  // BEV: JSON and the bare PNG.
  const json direction = {{"standing", "sofa"}, {"facing", "tv"}, {"target", "stove"}};
  const json route = {{"start", "bed"}, {"facing", "wardrobe"}, {"waypoints", {"desk"}}, {"target", "sofa"}};
  r.post(200, s + "/bev/relative-direction", direction);
  r.post(200, s + "/bev/relative-direction", direction, {{"Accept", "image/png"}});
  r.post(400, s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "sofa"}, {"target", "tv"}});
  r.post(404, s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "tv"}, {"target", "unicorn"}});
  r.post(400, s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "tv"}, {"target", "stove"}, {"width", 64}});
  r.post(200, s + "/bev/route", route);
  r.post(200, s + "/bev/route", route, {{"Accept", "image/png"}});
  r.post(400, s + "/bev/route", {{"start", "bed"}, {"facing", "wardrobe"}});
  r.post(200, s + "/bev/route", {{"start", "bed"}, {"facing", "bed"}, {"facing_mode", "back_to"}, {"target", "attic door"}});

  // Egocentric frames.
  r.send(200, "GET", s + "/frames");
  r.send(200, "GET", s + "/frames?offset=2&limit=3");
  r.send(400, "GET", s + "/frames?offset=-1");
  r.send(400, "GET", s + "/frames?limit=many");
  r.send(400, "GET", "/v1/scenes/scene0999_00/frames");  // no posed frames
  r.send(404, "GET", "/v1/scenes/nope/frames");
  r.send(401, "POST", s + "/frames", "{}");
  r.send(200, "GET", s + "/frames/0/image");
  r.send(404, "GET", s + "/frames/99999/image");
  r.send(400, "GET", s + "/frames/first/image");
  r.send(404, "GET", "/v1/scenes/tricky/frames/0/image");
  r.send(404, "GET", "/v1/scenes/tricky/frames/1/image");
  r.send(400, "GET", "/v1/scenes/scene0999_00/frames/0/image");
  r.send(405, "POST", s + "/frames/0/image", "{}");
  r.post(200, s + "/frames/rank", {{"classes", {"sofa"}}, {"k", 2}});
  r.post(404, s + "/frames/rank", {{"classes", {"unicorn"}}});
  r.post(400, s + "/frames/rank", json::object());
  r.post(400, s + "/frames/rank", {{"classes", {"sofa"}}, {"params", {{"d_max", "far"}}}});
  r.post(400, "/v1/scenes/scene0999_00/frames/rank", {{"classes", {"chair"}}});
  r.post(200, s + "/appearance-order", {{"classes", {"bed", "toilet", "sofa"}}});
  r.post(400, s + "/appearance-order", {{"classes", json::array()}});
  r.post(400, s + "/appearance-order", {{"classes", {"sofa", "couch"}}});

  // /v1/answer: the rules backbone, the model backbone and routing, every refusal.
  const std::string direction_question =
      "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, "
      "back-left, or back-right?";
  const json options = {"A. back-right", "B. front-right", "C. front-left", "D. back-left"};
  const auto ask = [&](int expected, json body) {
    if (!body.contains("scene_id")) body["scene_id"] = "apartment";
    r.post(expected, "/v1/answer", body);
  };
  ask(200, {{"question", "How many chair(s) are in this room?"}});
  ask(200, {{"question", direction_question}, {"options", options}, {"include_evidence", false}});
  ask(200, {{"question", "What color is the sofa?"}});  // needs a model
  mock.script(json::array({{{"text", "Looking at the arrow: (C) front-left."}}}));
  ask(200, {{"question", direction_question}, {"options", options}, {"backbone", "mllm"}});
  mock.script(json::array(
      {{{"tool_call", {{"name", "distance"}, {"arguments", {{"class_a", "sofa"}, {"class_b", "tv"}}}}}},
       {{"text", "The distance is 4.2 m."}}}));
  ask(200, {{"question", "Measuring from the closest point of each object, what is the distance between the sofa "
                    "and the tv (in meters)?"},
       {"backbone", "mllm"},
       {"routing", "model"}});
  mock.script(json::array({{{"text", "The sofa is grey."}}}));
  ask(200, {{"question", "What color is the sofa?"}, {"backbone", "mllm"}, {"method", "video"}, {"k", 2}});
  ask(400, {{"question", "How many chair(s) are in this room?"}, {"backbone", "oracle"}});
  ask(400, {{"question", "How many chair(s) are in this room?"}, {"k", 0}});
  ask(422, {{"question", "Sing me a song about the weather."}});
  ask(404, {{"scene_id", "nope"}, {"question", "How many chair(s) are in this room?"}});
  mock.script(json::array({{{"fault", "status"}, {"status", 500}}, {{"fault", "status"}, {"status", 500}}}));
  ask(502, {{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  mock.script(json::array({{{"fault", "delay"}, {"ms", 5000}, {"text", "late"}}}));
  ask(504, {{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  r.send(405, "GET", "/v1/answer");

  // The OpenAI-compatible routes: the models, a completion (rules and model
  // backed), a stream, and refusals.
  r.send(200, "GET", "/v1/models");
  r.send(200, "GET", "/v1/models/graft/apartment");
  r.send(404, "GET", "/v1/models/graft/nope");
  const json count_turn = json::array({{{"role", "user"}, {"content", "How many chair(s) are in this room?"}}});
  r.post(200, "/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", count_turn}});
  r.post(200, "/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", count_turn}, {"stream", true},
                                  {"stream_options", {{"include_usage", true}}}});
  mock.script(json::array({{{"text", "(C) front-left."}}}));
  r.post(200, "/v1/chat/completions",
         {{"model", "graft/apartment"},
          {"messages", json::array({{{"role", "user"}, {"content", direction_question}}})},
          {"graft", {{"options", options}, {"backbone", "mllm"}}}});
  r.post(404, "/v1/chat/completions", {{"model", "gpt-4o"}, {"messages", count_turn}});
  r.post(400, "/v1/chat/completions", {{"model", "graft/apartment"}});
  r.post(422, "/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", json::array({{{"role", "user"}, {"content", "Sing me a song."}}})}});
  r.send(405, "GET", "/v1/chat/completions");
  r.send(405, "POST", "/v1/models");

  // /mcp: a request, a batch, a notification, a parse error, a refused
  // protocol version, and GET (no server-initiated stream).
  const json call = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "tools/call"},
                     {"params", {{"name", "count"}, {"arguments", {{"scene_id", "apartment"}, {"class", "chair"}}}}}};
  r.post(200, "/mcp", call);
  r.post(400, "/mcp", json::array({call, {{"jsonrpc", "2.0"}, {"id", "b"}, {"method", "ping"}}}));
  r.post(202, "/mcp", {{"jsonrpc", "2.0"}, {"method", "notifications/initialized"}});
  r.send(400, "POST", "/mcp", "{not json");
  r.post(400, "/mcp", {{"jsonrpc", "2.0"}, {"id", 2}, {"method", "ping"}}, {{"MCP-Protocol-Version", "1999-01-01"}});
  r.send(405, "GET", "/mcp");

  // The inspector's files and this description, built into the binary.
  r.send(200, "GET", "/");
  r.send(200, "GET", "/inspector/inspector.js");
  r.send(200, "GET", "/inspector/inspector.css");
  r.send(404, "GET", "/inspector/missing.js");
  r.send(200, "GET", "/openapi.yaml");
  r.send(405, "DELETE", "/openapi.yaml");
  for (const char* path : {"/", "/inspector/inspector.js", "/openapi.yaml", "/mcp"}) r.send(204, "OPTIONS", path);

  // What every POST route refuses alike: another method, an unknown scene, a
  // body that is not JSON, a body over server.body_limit_bytes.
  const std::string oversized = "{\"class\": \"" + std::string(1100 * 1024, 'a') + "\"}";
  for (const std::string route : {"/tools/count", "/tools/size", "/tools/distance", "/tools/proximity", "/tools/room",
                                  "/bev/relative-direction", "/bev/route", "/frames/rank", "/appearance-order"}) {
    r.send(405, "GET", s + route);
    r.post(404, "/v1/scenes/nope" + route, json::object());
    r.send(415, "POST", s + route, "class=chair", {}, "application/x-www-form-urlencoded");
    r.send(413, "POST", s + route, oversized);
  }
  r.send(415, "POST", "/v1/answer", "question=hi", {}, "text/plain");
  r.send(413, "POST", "/v1/answer", oversized);

  // OPTIONS on every path (a preflight from a listed origin on one), the
  // metrics, and a Host the server does not answer to.
  for (const std::string& path : std::vector<std::string>{"/health", "/ready", "/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools",
                                 s + "/tools/count", s + "/tools/size", s + "/tools/distance", s + "/tools/proximity",
                                 s + "/tools/room", s + "/bev/relative-direction", s + "/bev/route", s + "/frames",
                                 s + "/frames/0/image", s + "/frames/rank", s + "/appearance-order", "/v1/answer",
                                 "/v1/models", "/v1/models/graft/apartment", "/v1/chat/completions"}) {
    r.send(204, "OPTIONS", path);
  }
  r.send(204, "OPTIONS", "/v1/answer", "", {{"Origin", "https://app.example"}, {"Access-Control-Request-Method", "POST"}});
  r.send(400, "OPTIONS", "/v1/tools", "", {{"Host", "rebound.example"}});
  r.send(200, "GET", "/metrics");
  r.send(405, "POST", "/metrics", "{}");
  r.send(400, "GET", "/v1/scenes", "", {{"Host", "rebound.example"}});

  // HTTP-level refusals, on a GET route too: the `default` response.
  httplib::Headers many;
  for (int i = 0; i < 150; ++i) many.emplace("X-Filler-" + std::to_string(i), "1");
  r.send(431, "GET", "/v1/tools", "", many);
}

// The admin routes: a create, a replace, a refused upload, ownership and
// If-Match refusals, a reload, a delete, and the keys they need.
void exercise_scene_writes(Recorder& r, const std::string& admin_key) {
  const httplib::Headers admin = {{"Authorization", "Bearer " + admin_key}};
  json scene = studio_scene();
  r.send(201, "PUT", "/v1/scenes/kitchen", scene.dump(), admin);
  r.send(200, "PUT", "/v1/scenes/kitchen", scene.dump(), admin);
  r.send(400, "PUT", "/v1/scenes/kitchen", "{\"format\": \"graft.scene/1\"}", admin);
  r.send(401, "PUT", "/v1/scenes/kitchen", scene.dump(), {{"Authorization", "Bearer wrong"}});
  r.send(412, "PUT", "/v1/scenes/kitchen", scene.dump(), {{"Authorization", "Bearer " + admin_key}, {"If-Match", "1-0000000000000000"}});
  r.send(415, "PUT", "/v1/scenes/kitchen", "a=1", admin, "text/plain");
  r.send(409, "PUT", "/v1/scenes/apartment", scene.dump(), admin);
  r.send(200, "POST", "/v1/admin/reload", "", admin);
  r.send(401, "POST", "/v1/admin/reload", "");
  r.send(405, "GET", "/v1/admin/reload", "", admin);
  r.send(204, "OPTIONS", "/v1/admin/reload");
  const json frame = {{"index", 9},
                      {"timestamp", 9.0},
                      {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {1, -1, 1.5}}}},
                      {"intrinsics", {{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}}};
  r.send(200, "POST", "/v1/scenes/kitchen/frames", json{{"frames", {frame}}}.dump(), admin);
  r.send(400, "POST", "/v1/scenes/kitchen/frames", json{{"frames", {frame}}}.dump(), admin);  // index 9 again
  r.send(409, "POST", "/v1/scenes/apartment/frames", json{{"frames", {frame}}}.dump(), admin);
  r.send(200, "DELETE", "/v1/scenes/kitchen", "", admin);
  r.send(404, "DELETE", "/v1/scenes/kitchen", "", admin);
  r.send(409, "DELETE", "/v1/scenes/apartment", "", admin);
}

TEST(OpenApiResponses, EveryOperationRepliesAsDocumented) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "yaml");
  const fs::path dir = make_temp_dir("openapi_responses");
  fs::create_directories(dir / "scenes" / "tricky");  // before anything is written into it
  write_scene_folder(dir / "scenes");
  write_json(dir / "scenes" / "tricky" / "scene.json", tricky_frames_scene());
  mock_model::MockProcess mock;
  write_config(dir / "graft.json",
               {{"model", {{"base_url", mock.base_url()}, {"model", "mock-vlm"}, {"timeout_s", 1.5}, {"attempt_timeout_s", 1.5},
                           {"retries", 1}, {"api_key_env", "GRAFT_TEST_UNSET_KEY"}}},
                {"server", {{"cors_allowed_origins", {"https://app.example"}},
                            {"admin_keys_file", (dir / "admin.keys").string()}}},
                {"live", {{"data_dir", (dir / "live").string()}}}});
  std::ofstream(dir / "admin.keys") << "openapi-admin-key\n";
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes", kSampleScene,
                        (dir / "scenes" / "studio.json").string(), (dir / "scenes" / "vsibench_meta_info.json").string(),
                        (dir / "scenes" / "broken.json").string(), (dir / "scenes" / "tricky" / "scene.json").string(),
                        "--port", "0"},
                       dir / "server.log");
  httplib::Client probe("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(probe)) << server.log();

  Recorder recorder(server.port());
  exercise_every_operation(recorder, mock);
  exercise_scene_writes(recorder, "openapi-admin-key");
  if (HasFatalFailure()) return;
  recorder.expect_statuses();
  for (int status : {200, 201, 204, 400, 401, 404, 405, 409, 412, 413, 415, 422, 431, 502, 504}) {
    EXPECT_TRUE(recorder.statuses().count(status)) << "no exchange was answered with " << status;
  }

  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << recorder.exchanges().dump(1);
  std::string output;
  const int status = check(exchanges_file, /*partial=*/false, dir / "graft.json", output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("validated " + std::to_string(recorder.exchanges().size()) + " of"), std::string::npos)
      << output;
  // Every success but the preflights (the front door's) is one of an operation's.
  const auto successes = std::count_if(recorder.exchanges().begin(), recorder.exchanges().end(), [](const json& e) {
    return e["status"].get<int>() / 100 == 2 && e["method"] != "OPTIONS";
  });
  EXPECT_NE(output.find(std::to_string(successes) + " success replies validated against the schemas the catalog names"),
            std::string::npos)
      << output;
}

// With inbound API keys: every protected operation's 401, with and without a
// key of another scheme, and the probes and preflights that need none.
TEST(OpenApiResponses, KeyedRepliesAsDocumented) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "yaml");
  const fs::path dir = make_temp_dir("openapi_keyed");
  const fs::path config = write_keyed_config(dir, "openapi-test-key-1");
  const auto server = start_ready_server(config, kSampleScene, dir);
  Recorder r(server->port());
  const std::string s = "/v1/scenes/apartment";
  r.send(200, "GET", "/health");
  r.send(200, "GET", "/ready");
  r.send(204, "OPTIONS", "/v1/answer");
  for (const std::string& path : std::vector<std::string>{"/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools", s + "/frames",
                                 s + "/frames/0/image", "/v1/models", "/v1/models/graft/apartment"}) {
    r.send(401, "GET", path);
    r.send(401, "GET", path, "", {{"Authorization", "Basic b3BlbmFwaTprZXk="}});
  }
  for (const std::string& path : std::vector<std::string>{s + "/tools/count", s + "/tools/size", s + "/tools/distance", s + "/tools/proximity",
                                 s + "/tools/room", s + "/bev/relative-direction", s + "/bev/route", s + "/frames/rank",
                                 s + "/appearance-order", std::string("/v1/answer"), std::string("/v1/chat/completions")}) {
    r.post(401, path, json::object());
    r.post(401, path, json::object(), {{"Authorization", "Bearer not-the-key"}});
  }
  r.send(200, "GET", "/v1/scenes", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  r.send(200, "GET", "/metrics", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  // No admin keys are configured: writes are refused whatever the key.
  r.send(403, "PUT", s, "{}", {{"Authorization", "Bearer openapi-test-key-1"}});
  r.send(403, "POST", "/v1/admin/reload", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  // The inspector's files need no key; /mcp does, like the routes its tools run.
  r.send(200, "GET", "/");
  r.send(200, "GET", "/openapi.yaml");
  r.post(401, "/mcp", {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "ping"}});
  r.post(200, "/mcp", {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "ping"}}, {{"Authorization", "Bearer openapi-test-key-1"}});
  r.expect_statuses();
  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << r.exchanges().dump(1);
  std::string output;
  EXPECT_EQ(check(exchanges_file, /*partial=*/true, config, output), 0) << output;
  std::printf("%s", output.c_str());
}

// While scenes load, /ready and the scene routes answer 503 as documented.
TEST(OpenApiResponses, LoadingRepliesAsDocumented) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "yaml");
  const fs::path dir = make_temp_dir("openapi_loading");
  write_config(dir / "graft.json", json::object());
  write_json(dir / "big.json", grid_scene("big", 5000));
  std::vector<std::string> args = {GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--port", "0",
                                   "--scenes"};
  // Each copy is parsed before it is found to be a duplicate: loading stays busy.
  for (int i = 0; i < 10; ++i) args.push_back((dir / "big.json").string());
  ServerProcess server(args, dir / "server.log");
  Recorder recorder(server.port());
  recorder.send(503, "GET", "/ready");
  recorder.send(503, "GET", "/v1/scenes");
  for (const std::string route : {"", "/graph", "/frames", "/frames/0/image"}) recorder.send(503, "GET", "/v1/scenes/big" + route);
  for (const std::string route : {"/tools/count", "/tools/size", "/tools/distance", "/tools/proximity", "/tools/room",
                                  "/bev/relative-direction", "/bev/route", "/frames/rank", "/appearance-order"}) {
    recorder.post(503, "/v1/scenes/big" + route, json::object());
  }
  recorder.post(503, "/v1/answer", {{"scene_id", "big"}, {"question", "How many chair(s) are in this room?"}});
  // Loading only ever ends: still loading now, it was loading for every
  // exchange, so each must have been the 503 it expects.
  httplib::Client probe("127.0.0.1", server.port());
  const auto still_loading = probe.Get("/ready");
  if (!still_loading || still_loading->status != 503) {
    GTEST_SKIP() << "loading finished before the last request";
  }
  recorder.expect_statuses();
  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << recorder.exchanges().dump(1);
  std::string output;
  EXPECT_EQ(check(exchanges_file, /*partial=*/true, dir / "graft.json", output), 0) << output;
  std::printf("%s", output.c_str());
  EXPECT_NE(output.find("validated " + std::to_string(recorder.exchanges().size()) + " of"), std::string::npos)
      << output;
}

}  // namespace
}  // namespace graft::testing
