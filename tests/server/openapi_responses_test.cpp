// Spec and server cannot drift: real replies of the real graft-server binary
// (with the real mock model behind /v1/answer) to every operation - successes,
// PNG replies and every error the test can provoke - are recorded and checked
// against openapi/openapi.yaml by openapi/check_responses.mjs (ajv in JSON
// Schema 2020-12 mode, as OpenAPI 3.1 requires). Without node or the pinned
// packages (`npm ci --prefix openapi`) the test skips, and fails under CI=true.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>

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

// Records every exchange in the form check_responses.mjs reads.
class Recorder {
 public:
  explicit Recorder(int port) : client_("127.0.0.1", port) { client_.set_read_timeout(30, 0); }

  void send(const std::string& method, const std::string& path, const std::string& body = "",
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
  void post(const std::string& path, const json& body, httplib::Headers headers = {}) {
    send("POST", path, body.dump(), std::move(headers));
  }

  const json& exchanges() const { return exchanges_; }
  const std::set<int>& statuses() const { return statuses_; }

 private:
  httplib::Client client_;
  json exchanges_ = json::array();
  std::set<int> statuses_;
};

// Runs the checker (`partial`: without requiring a 2xx of every operation);
// returns its exit status and what it printed.
int check(const fs::path& exchanges_file, bool partial, std::string& output) {
  return run_node((kOpenApiDir / "check_responses.mjs").string() + (partial ? " --partial " : " ") +
                      (kOpenApiDir / "openapi.yaml").string() + " " + exchanges_file.string(),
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
  r.send("GET", "/health");
  r.send("HEAD", "/health");
  r.send("POST", "/health", "{}");
  r.send("GET", "/ready");
  r.send("DELETE", "/ready");
  r.send("GET", "/v1/scenes");
  r.send("PUT", "/v1/scenes", "{}");
  r.send("GET", s);
  r.send("GET", "/v1/scenes/scene0999_00");
  r.send("GET", "/v1/scenes/nope");
  r.send("POST", s, "{}");
  r.send("GET", s + "/graph");
  r.send("GET", "/v1/scenes/scene0999_00/graph");
  r.send("GET", "/v1/scenes/nope/graph");
  r.send("DELETE", s + "/graph");
  r.send("GET", "/v1/tools");
  r.send("POST", "/v1/tools", "{}");

  // The tools, and the refusals every POST route shares.
  r.send("POST", s + "/tools/count");  // an empty body counts every class
  r.post(s + "/tools/count", {{"class", "chair"}});
  r.post(s + "/tools/count", {{"class", "unicorn"}});
  r.post(s + "/tools/count", {{"class", 3}});
  r.send("POST", s + "/tools/count", "{\"class\": ");
  r.post(s + "/tools/size", {{"class", "sofa"}});
  r.post(s + "/tools/size", {{"class", "chair"}});  // several instances
  r.post(s + "/tools/size", json::object());
  r.post(s + "/tools/distance", {{"class_a", "sofa"}, {"class_b", "tv"}});
  r.post(s + "/tools/distance", {{"class_a", "sofa"}});
  r.post(s + "/tools/proximity", {{"anchor", "sofa"}, {"candidates", {"tv", "stove", "bed"}}});
  r.post(s + "/tools/proximity", {{"anchor", "sofa"}, {"candidates", json::array()}});
  r.post(s + "/tools/room", json::object());
  r.post(s + "/tools/room", {{"room_id", "living_room"}});
  r.post(s + "/tools/room", {{"room_id", "attic"}});
  r.post(s + "/tools/room", {{"room_id", "attic"}, {"extra", 1}});

  // BEV: JSON and the bare PNG.
  const json direction = {{"standing", "sofa"}, {"facing", "tv"}, {"target", "stove"}};
  const json route = {{"start", "bed"}, {"facing", "wardrobe"}, {"waypoints", {"desk"}}, {"target", "sofa"}};
  r.post(s + "/bev/relative-direction", direction);
  r.post(s + "/bev/relative-direction", direction, {{"Accept", "image/png"}});
  r.post(s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "sofa"}, {"target", "tv"}});
  r.post(s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "tv"}, {"target", "unicorn"}});
  r.post(s + "/bev/relative-direction", {{"standing", "sofa"}, {"facing", "tv"}, {"target", "stove"}, {"width", 64}});
  r.post(s + "/bev/route", route);
  r.post(s + "/bev/route", route, {{"Accept", "image/png"}});
  r.post(s + "/bev/route", {{"start", "bed"}, {"facing", "wardrobe"}});
  r.post(s + "/bev/route", {{"start", "bed"}, {"facing", "bed"}, {"facing_mode", "back_to"}, {"target", "attic door"}});

  // Egocentric frames.
  r.send("GET", s + "/frames");
  r.send("GET", s + "/frames?offset=2&limit=3");
  r.send("GET", s + "/frames?offset=-1");
  r.send("GET", s + "/frames?limit=many");
  r.send("GET", "/v1/scenes/scene0999_00/frames");
  r.send("GET", "/v1/scenes/nope/frames");
  r.send("POST", s + "/frames", "{}");
  r.send("GET", s + "/frames/0/image");
  r.send("GET", s + "/frames/99999/image");
  r.send("GET", s + "/frames/first/image");
  r.send("GET", "/v1/scenes/tricky/frames/0/image");
  r.send("GET", "/v1/scenes/tricky/frames/1/image");
  r.send("GET", "/v1/scenes/scene0999_00/frames/0/image");
  r.send("POST", s + "/frames/0/image", "{}");
  r.post(s + "/frames/rank", {{"classes", {"sofa"}}, {"k", 2}});
  r.post(s + "/frames/rank", {{"classes", {"unicorn"}}});
  r.post(s + "/frames/rank", json::object());
  r.post(s + "/frames/rank", {{"classes", {"sofa"}}, {"params", {{"d_max", "far"}}}});
  r.post("/v1/scenes/scene0999_00/frames/rank", {{"classes", {"sofa"}}});
  r.post(s + "/appearance-order", {{"classes", {"bed", "toilet", "sofa"}}});
  r.post(s + "/appearance-order", {{"classes", json::array()}});
  r.post(s + "/appearance-order", {{"classes", {"sofa", "couch"}}});

  // /v1/answer: the rules backbone, the model backbone and routing, every refusal.
  const std::string direction_question =
      "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, "
      "back-left, or back-right?";
  const json options = {"A. back-right", "B. front-right", "C. front-left", "D. back-left"};
  const auto ask = [&](json body) {
    if (!body.contains("scene_id")) body["scene_id"] = "apartment";
    r.post("/v1/answer", body);
  };
  ask({{"question", "How many chair(s) are in this room?"}});
  ask({{"question", direction_question}, {"options", options}, {"include_evidence", false}});
  ask({{"question", "What color is the sofa?"}});  // needs a model
  mock.script(json::array({{{"text", "Looking at the arrow: (C) front-left."}}}));
  ask({{"question", direction_question}, {"options", options}, {"backbone", "mllm"}});
  mock.script(json::array(
      {{{"tool_call", {{"name", "distance"}, {"arguments", {{"class_a", "sofa"}, {"class_b", "tv"}}}}}},
       {{"text", "The distance is 4.2 m."}}}));
  ask({{"question", "Measuring from the closest point of each object, what is the distance between the sofa "
                    "and the tv (in meters)?"},
       {"backbone", "mllm"},
       {"routing", "model"}});
  mock.script(json::array({{{"text", "The sofa is grey."}}}));
  ask({{"question", "What color is the sofa?"}, {"backbone", "mllm"}, {"method", "video"}, {"k", 2}});
  ask({{"question", "How many chair(s) are in this room?"}, {"backbone", "oracle"}});
  ask({{"question", "How many chair(s) are in this room?"}, {"k", 0}});
  ask({{"question", "Sing me a song about the weather."}});
  ask({{"scene_id", "nope"}, {"question", "How many chair(s) are in this room?"}});
  mock.script(json::array({{{"fault", "status"}, {"status", 500}}, {{"fault", "status"}, {"status", 500}}}));
  ask({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  mock.script(json::array({{{"fault", "delay"}, {"ms", 5000}, {"text", "late"}}}));
  ask({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  r.send("GET", "/v1/answer");

  // The OpenAI-compatible routes: the models, a completion (rules and model
  // backed), a stream, and refusals.
  r.send("GET", "/v1/models");
  r.send("GET", "/v1/models/graft/apartment");
  r.send("GET", "/v1/models/graft/nope");
  const json count_turn = json::array({{{"role", "user"}, {"content", "How many chair(s) are in this room?"}}});
  r.post("/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", count_turn}});
  r.post("/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", count_turn}, {"stream", true},
                                  {"stream_options", {{"include_usage", true}}}});
  mock.script(json::array({{{"text", "(C) front-left."}}}));
  r.post("/v1/chat/completions",
         {{"model", "graft/apartment"},
          {"messages", json::array({{{"role", "user"}, {"content", direction_question}}})},
          {"graft", {{"options", options}, {"backbone", "mllm"}}}});
  r.post("/v1/chat/completions", {{"model", "gpt-4o"}, {"messages", count_turn}});
  r.post("/v1/chat/completions", {{"model", "graft/apartment"}});
  r.post("/v1/chat/completions", {{"model", "graft/apartment"}, {"messages", json::array({{{"role", "user"}, {"content", "Sing me a song."}}})}});
  r.send("GET", "/v1/chat/completions");
  r.send("POST", "/v1/models");

  // /mcp: a request, a batch, a notification, a parse error, a refused
  // protocol version, and GET (no server-initiated stream).
  const json call = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "tools/call"},
                     {"params", {{"name", "count"}, {"arguments", {{"scene_id", "apartment"}, {"class", "chair"}}}}}};
  r.post("/mcp", call);
  r.post("/mcp", json::array({call, {{"jsonrpc", "2.0"}, {"id", "b"}, {"method", "ping"}}}));
  r.post("/mcp", {{"jsonrpc", "2.0"}, {"method", "notifications/initialized"}});
  r.send("POST", "/mcp", "{not json");
  r.post("/mcp", {{"jsonrpc", "2.0"}, {"id", 2}, {"method", "ping"}}, {{"MCP-Protocol-Version", "1999-01-01"}});
  r.send("GET", "/mcp");

  // The inspector's files and this description, built into the binary.
  r.send("GET", "/");
  r.send("GET", "/inspector/inspector.js");
  r.send("GET", "/inspector/inspector.css");
  r.send("GET", "/inspector/missing.js");
  r.send("GET", "/openapi.yaml");
  r.send("DELETE", "/openapi.yaml");
  for (const char* path : {"/", "/inspector/inspector.js", "/openapi.yaml", "/mcp"}) r.send("OPTIONS", path);

  // What every POST route refuses alike: another method, an unknown scene, a
  // body that is not JSON, a body over server.body_limit_bytes.
  const std::string oversized = "{\"class\": \"" + std::string(1100 * 1024, 'a') + "\"}";
  for (const std::string route : {"/tools/count", "/tools/size", "/tools/distance", "/tools/proximity", "/tools/room",
                                  "/bev/relative-direction", "/bev/route", "/frames/rank", "/appearance-order"}) {
    r.send("GET", s + route);
    r.post("/v1/scenes/nope" + route, json::object());
    r.send("POST", s + route, "class=chair", {}, "application/x-www-form-urlencoded");
    r.send("POST", s + route, oversized);
  }
  r.send("POST", "/v1/answer", "question=hi", {}, "text/plain");
  r.send("POST", "/v1/answer", oversized);

  // OPTIONS on every path (a preflight from a listed origin on one), the
  // metrics, and a Host the server does not answer to.
  for (const std::string& path : std::vector<std::string>{"/health", "/ready", "/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools",
                                 s + "/tools/count", s + "/tools/size", s + "/tools/distance", s + "/tools/proximity",
                                 s + "/tools/room", s + "/bev/relative-direction", s + "/bev/route", s + "/frames",
                                 s + "/frames/0/image", s + "/frames/rank", s + "/appearance-order", "/v1/answer",
                                 "/v1/models", "/v1/models/graft/apartment", "/v1/chat/completions"}) {
    r.send("OPTIONS", path);
  }
  r.send("OPTIONS", "/v1/answer", "", {{"Origin", "https://app.example"}, {"Access-Control-Request-Method", "POST"}});
  r.send("OPTIONS", "/v1/tools", "", {{"Host", "rebound.example"}});
  r.send("GET", "/metrics");
  r.send("POST", "/metrics", "{}");
  r.send("GET", "/v1/scenes", "", {{"Host", "rebound.example"}});

  // HTTP-level refusals, on a GET route too: the `default` response.
  httplib::Headers many;
  for (int i = 0; i < 150; ++i) many.emplace("X-Filler-" + std::to_string(i), "1");
  r.send("GET", "/v1/tools", "", many);
}

// The admin routes: a create, a replace, a refused upload, ownership and
// If-Match refusals, a reload, a delete, and the keys they need.
void exercise_scene_writes(Recorder& r, const std::string& admin_key) {
  const httplib::Headers admin = {{"Authorization", "Bearer " + admin_key}};
  json scene = studio_scene();
  r.send("PUT", "/v1/scenes/kitchen", scene.dump(), admin);          // 201
  r.send("PUT", "/v1/scenes/kitchen", scene.dump(), admin);          // 200
  r.send("PUT", "/v1/scenes/kitchen", "{\"format\": \"graft.scene/1\"}", admin);  // 400
  r.send("PUT", "/v1/scenes/kitchen", scene.dump(), {{"Authorization", "Bearer wrong"}});  // 401
  r.send("PUT", "/v1/scenes/kitchen", scene.dump(), {{"Authorization", "Bearer " + admin_key}, {"If-Match", "1-0000000000000000"}});  // 412
  r.send("PUT", "/v1/scenes/kitchen", "a=1", admin, "text/plain");  // 415
  r.send("PUT", "/v1/scenes/apartment", scene.dump(), admin);        // 409
  r.send("POST", "/v1/admin/reload", "", admin);
  r.send("POST", "/v1/admin/reload", "");                            // 401
  r.send("GET", "/v1/admin/reload", "", admin);                      // 405
  r.send("OPTIONS", "/v1/admin/reload");
  const json frame = {{"index", 9},
                      {"timestamp", 9.0},
                      {"world_from_cam", {{"rotation", {{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}}, {"translation", {1, -1, 1.5}}}},
                      {"intrinsics", {{"fx", 500}, {"fy", 500}, {"cx", 320}, {"cy", 240}, {"width", 640}, {"height", 480}}}};
  r.send("POST", "/v1/scenes/kitchen/frames", json{{"frames", {frame}}}.dump(), admin);
  r.send("POST", "/v1/scenes/kitchen/frames", json{{"frames", {frame}}}.dump(), admin);  // 400: index 9 again
  r.send("POST", "/v1/scenes/apartment/frames", json{{"frames", {frame}}}.dump(), admin);  // 409
  r.send("DELETE", "/v1/scenes/kitchen", "", admin);
  r.send("DELETE", "/v1/scenes/kitchen", "", admin);                 // 404
  r.send("DELETE", "/v1/scenes/apartment", "", admin);               // 409
}

TEST(OpenApiResponses, EveryOperationRepliesAsDocumented) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "yaml");
  const fs::path dir = make_temp_dir("openapi_responses");
  write_scene_folder(dir / "scenes");
  fs::create_directories(dir / "scenes" / "tricky");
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
  for (int status : {200, 201, 204, 400, 401, 404, 405, 409, 412, 413, 415, 422, 431, 502, 504}) {
    EXPECT_TRUE(recorder.statuses().count(status)) << "no exchange was answered with " << status;
  }

  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << recorder.exchanges().dump(1);
  std::string output;
  const int status = check(exchanges_file, /*partial=*/false, output);
  std::printf("%s", output.c_str());
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("validated " + std::to_string(recorder.exchanges().size()) + " of"), std::string::npos)
      << output;
}

// With inbound API keys: every protected operation's 401, with and without a
// key of another scheme, and the probes and preflights that need none.
TEST(OpenApiResponses, KeyedRepliesAsDocumented) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "ajv", "yaml");
  const fs::path dir = make_temp_dir("openapi_keyed");
  const auto server = start_ready_server(write_keyed_config(dir, "openapi-test-key-1"), kSampleScene, dir);
  Recorder r(server->port());
  const std::string s = "/v1/scenes/apartment";
  r.send("GET", "/health");
  r.send("GET", "/ready");
  r.send("OPTIONS", "/v1/answer");
  for (const std::string& path : std::vector<std::string>{"/metrics", "/v1/scenes", s, s + "/graph", "/v1/tools", s + "/frames",
                                 s + "/frames/0/image", "/v1/models", "/v1/models/graft/apartment"}) {
    r.send("GET", path);
    r.send("GET", path, "", {{"Authorization", "Basic b3BlbmFwaTprZXk="}});
  }
  for (const std::string& path : std::vector<std::string>{s + "/tools/count", s + "/tools/size", s + "/tools/distance", s + "/tools/proximity",
                                 s + "/tools/room", s + "/bev/relative-direction", s + "/bev/route", s + "/frames/rank",
                                 s + "/appearance-order", std::string("/v1/answer"), std::string("/v1/chat/completions")}) {
    r.post(path, json::object());
    r.post(path, json::object(), {{"Authorization", "Bearer not-the-key"}});
  }
  r.send("GET", "/v1/scenes", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  r.send("GET", "/metrics", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  // No admin keys are configured: writes are refused whatever the key.
  r.send("PUT", s, "{}", {{"Authorization", "Bearer openapi-test-key-1"}});
  r.send("POST", "/v1/admin/reload", "", {{"Authorization", "Bearer openapi-test-key-1"}});
  // The inspector's files need no key; /mcp does, like the routes its tools run.
  r.send("GET", "/");
  r.send("GET", "/openapi.yaml");
  r.post("/mcp", {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "ping"}});
  r.post("/mcp", {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "ping"}}, {{"Authorization", "Bearer openapi-test-key-1"}});
  EXPECT_TRUE(r.statuses().count(401));
  EXPECT_TRUE(r.statuses().count(403));
  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << r.exchanges().dump(1);
  std::string output;
  EXPECT_EQ(check(exchanges_file, /*partial=*/true, output), 0) << output;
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
  recorder.send("GET", "/ready");
  recorder.send("GET", "/v1/scenes");
  for (const std::string route : {"", "/graph", "/frames", "/frames/0/image"}) recorder.send("GET", "/v1/scenes/big" + route);
  for (const std::string route : {"/tools/count", "/tools/size", "/tools/distance", "/tools/proximity", "/tools/room",
                                  "/bev/relative-direction", "/bev/route", "/frames/rank", "/appearance-order"}) {
    recorder.post("/v1/scenes/big" + route, json::object());
  }
  recorder.post("/v1/answer", {{"scene_id", "big"}, {"question", "How many chair(s) are in this room?"}});
  if (!recorder.statuses().count(503)) GTEST_SKIP() << "loading finished before the first request";
  const fs::path exchanges_file = dir / "exchanges.json";
  std::ofstream(exchanges_file) << recorder.exchanges().dump(1);
  std::string output;
  EXPECT_EQ(check(exchanges_file, /*partial=*/true, output), 0) << output;
  std::printf("%s", output.c_str());
  EXPECT_NE(output.find("validated " + std::to_string(recorder.exchanges().size()) + " of"), std::string::npos)
      << output;
}

}  // namespace
}  // namespace graft::testing
