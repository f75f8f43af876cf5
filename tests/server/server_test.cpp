// Black-box tests of the real graft-server binary over loopback HTTP.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <memory>
#include <regex>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr std::size_t kBodyLimit = 4096;

// One server for the route tests: fixture scenes (three good files, two
// broken), a small body limit, and one extra synonym from the config.
class ServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("server"));
    fs::create_directories(*dir_ / "scenes");
    write_scene_folder(*dir_ / "scenes");
    write_config(*dir_ / "graft.json",
                 {{"server", {{"body_limit_bytes", kBodyLimit}, {"threads", 4}}},
                  {"synonyms", {{"settee", "sofa"}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(),
                                 "--scenes", (*dir_ / "scenes").string(), "--host", "127.0.0.1",
                                 "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
    snapshot_ = new json(get(client, "/v1/scenes/test_apartment").body);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete snapshot_;
    delete dir_;
  }

  void SetUp() override {
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_keep_alive(true);
    client_->set_tcp_nodelay(true);  // no Nagle wait between header and body writes
  }

  // Called after every bad request: the same scene data is still served and a
  // tool still computes.
  void expect_still_serving() {
    const Reply scene = get(*client_, "/v1/scenes/test_apartment");
    ASSERT_EQ(scene.status, 200) << scene.raw;
    EXPECT_EQ(scene.body, *snapshot_);
    const Reply distance = post(*client_, "/v1/scenes/test_apartment/tools/distance",
                                json{{"class_a", "table"}, {"class_b", "sofa"}});
    ASSERT_EQ(distance.status, 200) << distance.raw;
    EXPECT_NEAR(distance.body["result"]["distance"].get<double>(), 1.55, 1e-9);
  }

  Reply tool(const std::string& scene, const std::string& name, const json& args) {
    return post(*client_, "/v1/scenes/" + scene + "/tools/" + name, args);
  }

  static fs::path* dir_;
  static ServerProcess* server_;
  static json* snapshot_;
  std::unique_ptr<httplib::Client> client_;
};

fs::path* ServerTest::dir_ = nullptr;
ServerProcess* ServerTest::server_ = nullptr;
json* ServerTest::snapshot_ = nullptr;

TEST_F(ServerTest, HealthIsOk) {
  const Reply r = get(*client_, "/health");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.body, (json{{"status", "ok"}}));
}

TEST_F(ServerTest, ReadyCountsLoadedScenesAndFailedFiles) {
  const Reply r = get(*client_, "/ready");
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["status"], "ready");
  EXPECT_EQ(r.body["scenes"], 4);  // apartment, studio, and two VSI-Bench scenes
  EXPECT_EQ(r.body["failed"], 2);  // broken.json and not_json.json
}

TEST_F(ServerTest, SceneListShowsScenesAndFailures) {
  const Reply r = get(*client_, "/v1/scenes");
  ASSERT_EQ(r.status, 200) << r.raw;
  std::map<std::string, json> scenes;
  for (const auto& s : r.body["scenes"]) scenes[s["id"]] = s;
  ASSERT_EQ(scenes.size(), 4u) << r.raw;
  EXPECT_EQ(scenes["test_apartment"]["format"], "graft.scene/1");
  EXPECT_EQ(scenes["test_apartment"]["objects"], 7);
  EXPECT_EQ(scenes["test_apartment"]["rooms"], 2);
  EXPECT_EQ(scenes["test_apartment"]["frames"], 2);
  EXPECT_EQ(scenes["test_studio"]["objects"], 3);
  // VSI-Bench scenes keep their own ids, numeric ones included.
  EXPECT_EQ(scenes["scene0999_00"]["format"], "vsibench.meta");
  EXPECT_EQ(scenes["41000001"]["objects"], 1);
  EXPECT_EQ(scenes.count("test_broken"), 0u);

  std::map<std::string, json> failed;
  for (const auto& f : r.body["failed"]) failed[fs::path(f["file"].get<std::string>()).filename()] = f;
  ASSERT_EQ(failed.size(), 2u) << r.raw;
  EXPECT_EQ(failed["broken.json"]["json_path"], "/objects/1/box/extents/1");
  EXPECT_NE(failed["broken.json"]["problem"].get<std::string>().find("positive"), std::string::npos);
  EXPECT_NE(failed["not_json.json"]["problem"].get<std::string>().find("invalid JSON"),
            std::string::npos);
}

TEST_F(ServerTest, SceneDetailHasRoomsClassesAndFrames) {
  const Reply r = get(*client_, "/v1/scenes/test_apartment");
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["id"], "test_apartment");
  EXPECT_EQ(r.body["frames"], 2);
  EXPECT_EQ(r.body["perception"], json({{"setting", "ground_truth"}}));
  ASSERT_EQ(r.body["rooms"].size(), 2u);
  EXPECT_EQ(r.body["rooms"][0]["id"], "living");
  EXPECT_EQ(r.body["rooms"][0]["floor_id"], "f1");
  std::map<std::string, int> counts;
  for (const auto& c : r.body["classes"]) counts[c["label"]] = c["count"];
  EXPECT_EQ(counts, (std::map<std::string, int>{{"chair", 2},
                                                 {"refrigerator", 1},
                                                 {"sofa", 1},
                                                 {"stove", 1},
                                                 {"table", 1},
                                                 {"tv", 1}}));
}

TEST_F(ServerTest, SceneDetailUsesDeclaredCountsForVsiBench) {
  const Reply r = get(*client_, "/v1/scenes/scene0999_00");
  ASSERT_EQ(r.status, 200) << r.raw;
  std::map<std::string, int> counts;
  for (const auto& c : r.body["classes"]) counts[c["label"]] = c["count"];
  EXPECT_EQ(counts["chair"], 3);  // object_counts, not the 2 boxes
  EXPECT_EQ(r.body["rooms"][0]["floor_area"], 20.5);
}

TEST_F(ServerTest, GraphIsTheNativeDocument) {
  const Reply r = get(*client_, "/v1/scenes/test_apartment/graph");
  ASSERT_EQ(r.status, 200) << r.raw;
  const json written = apartment_scene();
  EXPECT_EQ(r.body["format"], "graft.scene/1");
  EXPECT_EQ(r.body["scene_id"], "test_apartment");
  ASSERT_EQ(r.body["objects"].size(), written["objects"].size());
  for (size_t i = 0; i < written["objects"].size(); ++i) {
    EXPECT_EQ(r.body["objects"][i]["id"], written["objects"][i]["id"]);
    EXPECT_EQ(r.body["objects"][i]["box"]["extents"], written["objects"][i]["box"]["extents"]);
  }
  EXPECT_EQ(r.body["frames"].size(), 2u);
  // A VSI-Bench scene comes back converted: one room holding its objects.
  const Reply vsi = get(*client_, "/v1/scenes/scene0999_00/graph");
  ASSERT_EQ(vsi.status, 200) << vsi.raw;
  EXPECT_EQ(vsi.body["format"], "graft.scene/1");
  EXPECT_EQ(vsi.body["rooms"].size(), 1u);
  EXPECT_EQ(vsi.body["objects"].size(), 3u);
  expect_error(get(*client_, "/v1/scenes/nope/graph"), 404, "not_found_error", "nope");
}

TEST_F(ServerTest, UnknownSceneIs404NamingIt) {
  expect_error(get(*client_, "/v1/scenes/no_such_scene"), 404, "not_found_error", "no_such_scene");
  expect_error(tool("no_such_scene", "count", json::object()), 404, "not_found_error",
               "no_such_scene");
  expect_still_serving();
}

TEST_F(ServerTest, ToolDefinitionsAreOpenAiFunctions) {
  const Reply r = get(*client_, "/v1/tools");
  ASSERT_EQ(r.status, 200) << r.raw;
  std::set<std::string> names;
  for (const auto& t : r.body["tools"]) {
    EXPECT_EQ(t["type"], "function");
    EXPECT_EQ(t["function"]["parameters"]["type"], "object");
    EXPECT_FALSE(t["function"]["description"].get<std::string>().empty());
    names.insert(t["function"]["name"]);
  }
  EXPECT_EQ(names, (std::set<std::string>{"count", "size", "distance", "proximity", "room"}));
}

TEST_F(ServerTest, DistanceIsSurfaceToSurface) {
  const Reply r = tool("test_apartment", "distance", {{"class_a", "table"}, {"class_b", "sofa"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["scene_id"], "test_apartment");
  EXPECT_EQ(r.body["tool"], "distance");
  EXPECT_NEAR(r.body["result"]["distance"].get<double>(), 1.55, 1e-9);
  // The nearer of the two chairs, and the rotated fridge's footprint.
  const Reply chair = tool("test_apartment", "distance", {{"class_a", "table"}, {"class_b", "chairs"}});
  ASSERT_EQ(chair.status, 200) << chair.raw;
  EXPECT_NEAR(chair.body["result"]["distance"].get<double>(), 0.15, 1e-9);
  const Reply fridge = tool("test_apartment", "distance", {{"class_a", "fridge"}, {"class_b", "stove"}});
  ASSERT_EQ(fridge.status, 200) << fridge.raw;
  EXPECT_NEAR(fridge.body["result"]["distance"].get<double>(), 0.85, 1e-9);
}

TEST_F(ServerTest, SynonymFromConfigIsUsed) {
  const Reply r = tool("test_apartment", "distance", {{"class_a", "table"}, {"class_b", "settee"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_NEAR(r.body["result"]["distance"].get<double>(), 1.55, 1e-9);
}

TEST_F(ServerTest, CountSizeProximityRoom) {
  const Reply all = tool("test_apartment", "count", json::object());
  ASSERT_EQ(all.status, 200) << all.raw;
  EXPECT_EQ(all.body["result"]["classes"].size(), 6u) << all.raw;

  const Reply chairs = tool("test_apartment", "count", {{"class", "Chairs"}});
  ASSERT_EQ(chairs.status, 200) << chairs.raw;
  ASSERT_EQ(chairs.body["result"]["classes"].size(), 1u) << chairs.raw;
  EXPECT_EQ(chairs.body["result"]["classes"][0]["count"], 2);

  const Reply declared = tool("scene0999_00", "count", {{"class", "chair"}});
  ASSERT_EQ(declared.status, 200) << declared.raw;
  EXPECT_EQ(declared.body["result"]["classes"][0]["count"], 3);

  const Reply size = tool("test_apartment", "size", {{"class", "refrigerator"}});
  ASSERT_EQ(size.status, 200) << size.raw;
  EXPECT_NEAR(size.body["result"]["longest"].get<double>(), 1.8, 1e-9);

  const Reply near = tool("test_apartment", "proximity",
                          {{"anchor", "table"}, {"candidates", {"sofa", "chair", "tv"}}});
  ASSERT_EQ(near.status, 200) << near.raw;
  EXPECT_EQ(near.body["result"]["nearest"], "chair");
  EXPECT_EQ(near.body["result"]["farthest"], "tv");

  const Reply rooms = tool("test_apartment", "room", json::object());
  ASSERT_EQ(rooms.status, 200) << rooms.raw;
  EXPECT_NEAR(rooms.body["result"]["total_floor_area"].get<double>(), 16.0 + 12.0, 1e-9);
  const Reply given = tool("scene0999_00", "room", json::object());
  ASSERT_EQ(given.status, 200) << given.raw;
  EXPECT_NEAR(given.body["result"]["total_floor_area"].get<double>(), 20.5, 1e-9);
}

TEST_F(ServerTest, EmptyBodyMeansNoArguments) {
  const Reply r = post(*client_, "/v1/scenes/test_apartment/tools/count", std::string());
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["result"]["classes"].size(), 6u);
}

TEST_F(ServerTest, InvalidJsonIs400) {
  expect_error(post(*client_, "/v1/scenes/test_apartment/tools/distance", std::string("{\"class_a\": ")),
               400, "invalid_request_error", "/class_a: invalid JSON at byte");
  expect_still_serving();
}

TEST_F(ServerTest, NonObjectBodyIs400) {
  expect_error(post(*client_, "/v1/scenes/test_apartment/tools/count", std::string("[1, 2]")), 400,
               "invalid_request_error", "/: must be an object, got array");
  // Deep nesting just under the body limit is refused, not a crash.
  expect_error(post(*client_, "/v1/scenes/test_apartment/tools/count",
                    std::string(kBodyLimit / 2, '[') + std::string(kBodyLimit / 2, ']')),
               400, "invalid_request_error", "nested deeper than 64 levels");
  expect_still_serving();
}

TEST_F(ServerTest, WrongArgumentTypeIs400NamingTheField) {
  expect_error(tool("test_apartment", "distance", {{"class_a", 3}, {"class_b", "sofa"}}), 400,
               "invalid_request_error", "class_a");
  expect_error(tool("test_apartment", "distance", {{"class_b", "sofa"}}), 400,
               "invalid_request_error", "class_a");
  expect_error(tool("test_apartment", "proximity", {{"anchor", "table"}, {"candidates", "sofa"}}),
               400, "invalid_request_error", "candidates");
  expect_still_serving();
}

TEST_F(ServerTest, UnknownClassIs404ListingTheSceneClasses) {
  const Reply r = tool("test_apartment", "distance", {{"class_a", "piano"}, {"class_b", "sofa"}});
  expect_error(r, 404, "not_found_error", "piano");
  EXPECT_NE(r.raw.find("refrigerator"), std::string::npos) << "should list the classes: " << r.raw;
  // Invalid UTF-8 in a class name still gets a well-formed JSON error.
  const Reply bytes =
      post(*client_, "/v1/scenes/test_apartment/tools/count", std::string("{\"class\": \"\xC3\x28\"}"));
  EXPECT_EQ(bytes.status, 400) << bytes.raw;
  EXPECT_EQ(bytes.body["error"]["code"], 400) << bytes.raw;
  EXPECT_EQ(bytes.body["error"]["type"], "invalid_request_error") << bytes.raw;
  expect_still_serving();
}

TEST_F(ServerTest, AmbiguousClassIs400ListingInstances) {
  const Reply r = tool("test_studio", "size", {{"class", "night stands"}});
  expect_error(r, 400, "invalid_request_error", "2 instances");
  EXPECT_EQ(r.body["error"]["details"]["instance_ids"], (json{"ns_1", "ns_2"})) << r.raw;
  expect_still_serving();
}

TEST_F(ServerTest, UnknownToolIs404NamingIt) {
  expect_error(tool("test_apartment", "teleport", json::object()), 404, "not_found_error", "teleport");
  expect_still_serving();
}

TEST_F(ServerTest, OversizedBodyIs413) {
  const std::string big = "{\"class\": \"" + std::string(kBodyLimit * 4, 'x') + "\"}";
  expect_error(post(*client_, "/v1/scenes/test_apartment/tools/count", big), 413,
               "payload_too_large", std::to_string(kBodyLimit));
  client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
  expect_still_serving();
}

TEST_F(ServerTest, UnknownRouteIs404) {
  expect_error(get(*client_, "/v2/nothing/here"), 404, "not_found_error", "/v2/nothing/here");
  expect_error(get(*client_, "/v1/scenes/test_apartment/tools"), 404, "not_found_error",
               "/v1/scenes/test_apartment/tools");
  expect_still_serving();
}

TEST_F(ServerTest, WrongMethodIs405WithAllow) {
  const Reply del = to_reply(client_->Delete("/v1/scenes"));
  expect_error(del, 405, "method_not_allowed_error", "DELETE");
  EXPECT_EQ(del.allow, "GET, OPTIONS");
  const Reply get_tool = get(*client_, "/v1/scenes/test_apartment/tools/count");
  expect_error(get_tool, 405, "method_not_allowed_error", "GET");
  EXPECT_EQ(get_tool.allow, "POST, OPTIONS");
  expect_still_serving();
}

TEST_F(ServerTest, AccessLogHasMethodPathStatusLatency) {
  ASSERT_EQ(get(*client_, "/health").status, 200);
  ASSERT_EQ(get(*client_, "/v2/logged-404").status, 404);
  // Lines are written after the response, in batches every 100 ms.
  std::string log;
  for (int i = 0; i < 300 && log.find("/v2/logged-404") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    log = server_->log();
  }
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(GET /health 200 \d+\.\d{3}ms)"))) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(GET /v2/logged-404 404 \d+\.\d{3}ms)"))) << log;
}

// ---- Servers of their own: start-up, loading and shutdown ----

std::vector<std::string> server_args(const fs::path& config, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {GRAFT_SERVER_BINARY, "--config", config.string(), "--port", "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// The fixture scenes in DIR/scenes, as a --scenes argument.
std::string scene_folder(const fs::path& dir) {
  fs::create_directories(dir / "scenes");
  write_scene_folder(dir / "scenes");
  return (dir / "scenes").string();
}

// Both shutdown signals: exit status 0, and the buffered access log is
// written out before the process exits.
TEST(ServerLifecycle, SigtermAndSigintExitZero) {
  for (const auto& [signal, name] : {std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGINT, "SIGINT"}}) {
    const fs::path dir = make_temp_dir(name);
    write_config(dir / "graft.json", json::object());
    ServerProcess server(server_args(dir / "graft.json", {"--scenes", scene_folder(dir)}),
                         dir / "log");
    httplib::Client client("127.0.0.1", server.port());
    ASSERT_TRUE(wait_until_ready(client)) << server.log();
    ASSERT_EQ(get(client, "/v1/scenes/test_studio").status, 200);
    EXPECT_EQ(server.stop(signal, 20), 0) << server.log();
    EXPECT_NE(server.log().find(std::string(name) + " received"), std::string::npos) << server.log();
    EXPECT_NE(server.log().find("GET /v1/scenes/test_studio 200"), std::string::npos)
        << server.log();
  }
}

// A big scene file named many times keeps the loader busy (each copy is parsed
// before it is found to be a duplicate), so the loading state can be seen.
std::vector<std::string> slow_scene_args(const fs::path& dir) {
  write_json(dir / "big.json", grid_scene("big", 5000));
  std::vector<std::string> args = {"--scenes"};
  for (int i = 0; i < 10; ++i) args.push_back((dir / "big.json").string());
  return args;
}

TEST(ServerLifecycle, ReadyIs503WhileScenesLoad) {
  const fs::path dir = make_temp_dir("loading");
  write_config(dir / "graft.json", json::object());
  ServerProcess server(server_args(dir / "graft.json", slow_scene_args(dir)), dir / "log");
  httplib::Client client("127.0.0.1", server.port());
  const Reply ready = get(client, "/ready");
  const Reply scene = get(client, "/v1/scenes/big");
  if (ready.status == 200) GTEST_SKIP() << "loading finished before the first request";
  expect_error(ready, 503, "unavailable_error", "loading");
  EXPECT_EQ(get(client, "/health").status, 200);  // alive while loading
  if (scene.status != 200) expect_error(scene, 503, "unavailable_error", "loading");
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  const Reply loaded = get(client, "/v1/scenes");
  ASSERT_EQ(loaded.status, 200);
  EXPECT_EQ(loaded.body["scenes"].size(), 1u);
  EXPECT_EQ(loaded.body["failed"].size(), 9u);  // the repeats: duplicate scene id
  EXPECT_EQ(get(client, "/v1/scenes/big").body["objects"], 5000);
}

TEST(ServerLifecycle, SigtermWhileLoadingExitsZero) {
  const fs::path dir = make_temp_dir("sigterm-loading");
  write_config(dir / "graft.json", json::object());
  ServerProcess server(server_args(dir / "graft.json", slow_scene_args(dir)), dir / "log");
  EXPECT_EQ(server.stop(SIGTERM, 20), 0) << server.log();
}

// A client that stops halfway through its body is cut off at the read
// timeout: the server then answers or closes, and keeps serving others.
TEST(ServerLifecycle, StalledClientIsCutOffByTheReadTimeout) {
  const fs::path dir = make_temp_dir("read-timeout");
  write_config(dir / "graft.json", {{"server", {{"read_timeout_s", 1}, {"threads", 1}}}});
  ServerProcess server(server_args(dir / "graft.json", {"--scenes", scene_folder(dir)}), dir / "log");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();

  const int sock = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(server.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::string partial =
      "POST /v1/scenes/test_studio/tools/count HTTP/1.1\r\nHost: localhost\r\n"
      "Content-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"cla";
  ASSERT_EQ(send(sock, partial.data(), partial.size(), 0), static_cast<ssize_t>(partial.size()));
  // Its worker is now waiting for the rest; it must give up on its own.
  std::string reply;
  bool server_closed = false;
  char buffer[4096];
  pollfd p{sock, POLLIN, 0};
  while (poll(&p, 1, 20000) > 0) {  // 20 s without a word: the worker is stuck
    const ssize_t n = recv(sock, buffer, sizeof buffer, 0);
    if (n <= 0) {
      server_closed = true;
      break;
    }
    reply.append(buffer, static_cast<size_t>(n));
  }
  close(sock);
  EXPECT_TRUE(server_closed);
  EXPECT_EQ(reply.rfind("HTTP/1.1 400", 0), 0u) << reply;
  EXPECT_NE(reply.find("read_timeout_s"), std::string::npos) << reply;
  // The freed worker serves the next client.
  EXPECT_EQ(get(client, "/v1/scenes/test_studio").status, 200);
}

TEST(ServerLifecycle, ScenesFromConfigResolveAgainstItsFolder) {
  const fs::path dir = make_temp_dir("config-scenes");
  fs::create_directories(dir / "conf" / "mine");
  write_json(dir / "conf" / "mine" / "studio.json", studio_scene());
  write_config(dir / "conf" / "graft.json", {{"scenes", {"mine"}}});
  ServerProcess server(server_args(dir / "conf" / "graft.json", {}), dir / "log");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  const Reply r = get(client, "/v1/scenes");
  ASSERT_EQ(r.body["scenes"].size(), 1u) << r.raw;
  EXPECT_EQ(r.body["scenes"][0]["id"], "test_studio");
}

TEST(ServerLifecycle, WithoutScenesItServesTheBundledSample) {
  const fs::path dir = make_temp_dir("sample");
  write_config(dir / "graft.json", json::object());
  ServerProcess server(server_args(dir / "graft.json", {}), dir / "log");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  const Reply r = get(client, "/v1/scenes");
  EXPECT_GE(r.body["scenes"].size(), 1u) << r.raw;
  EXPECT_TRUE(r.body["failed"].empty()) << r.raw;
}

TEST(ServerCommandLine, BadConfigValueExits2NamingTheSetting) {
  const fs::path dir = make_temp_dir("bad-config");
  write_config(dir / "graft.json", {{"server", {{"threads", 0}}}});
  std::string output;
  EXPECT_EQ(run_to_exit(server_args(dir / "graft.json", {}), output, 20), 2);
  EXPECT_NE(output.find("/server/threads"), std::string::npos) << output;

  write_config(dir / "typo.json", {{"server", {{"thread_count", 4}}}});
  EXPECT_EQ(run_to_exit(server_args(dir / "typo.json", {}), output, 20), 2);
  EXPECT_NE(output.find("/server/thread_count: unknown field"), std::string::npos) << output;

  EXPECT_EQ(run_to_exit(server_args(dir / "missing.json", {}), output, 20), 2);
  EXPECT_NE(output.find("missing.json"), std::string::npos) << output;
}

TEST(ServerCommandLine, BadArgumentsExit2) {
  std::string output;
  EXPECT_EQ(run_to_exit({GRAFT_SERVER_BINARY, "--port", "http"}, output, 20), 2);
  EXPECT_NE(output.find("--port"), std::string::npos) << output;
  EXPECT_EQ(run_to_exit({GRAFT_SERVER_BINARY, "--bogus"}, output, 20), 2);
  EXPECT_NE(output.find("--bogus"), std::string::npos) << output;
  EXPECT_EQ(run_to_exit({GRAFT_SERVER_BINARY, "--scenes"}, output, 20), 2);
  EXPECT_NE(output.find("--scenes"), std::string::npos) << output;
}

TEST(ServerCommandLine, PortInUseExits1) {
  const fs::path dir = make_temp_dir("port-in-use");
  write_config(dir / "graft.json", json::object());
  const std::string scenes = scene_folder(dir);
  ServerProcess first(server_args(dir / "graft.json", {"--scenes", scenes}), dir / "log");
  std::string output;
  EXPECT_EQ(run_to_exit({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--port",
                         std::to_string(first.port()), "--scenes", scenes},
                        output, 20),
            1);
  EXPECT_NE(output.find("cannot listen"), std::string::npos) << output;
}

// A scene built from a detector's boxes (a manifest's "detections") is served
// like any other, and says how it was built.
TEST(DetectedScenes, ServeTheirPerceptionAndAnswerTools) {
  const fs::path dir = make_temp_dir("detected");
  fs::create_directories(dir / "scenes" / "preds");
  std::ofstream(dir / "scenes" / "preds" / "scene0002_00.json")
      << R"({"labels_3d": [2, 2, 4], "scores_3d": [0.9, 0.8, 0.7],
             "bboxes_3d": [[1, 2, 0, 0.6, 0.4, 0.8, 0], [3, 2, 0, 0.6, 0.4, 0.8, 0], [2, 0, 0, 1.2, 0.8, 0.7, 0]],
             "box_type_3d": "Depth"})";
  std::ofstream(dir / "scenes" / "manifest.json")
      << R"({"format": "graft.manifest/1", "detections": {"scene0002_00": {"kind": "mmdet3d",
             "predictions": "preds/scene0002_00.json", "label_space": "unidet3d_scannet", "score_threshold": 0.3}}})";
  write_config(dir / "graft.json", json::object());
  const auto server = start_ready_server(dir / "graft.json", dir / "scenes", dir);
  httplib::Client client("127.0.0.1", server->port());
  const Reply r = get(client, "/v1/scenes/scene0002_00");
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["format"], "detections.mmdet3d");
  EXPECT_EQ(r.body["perception"]["setting"], "detected");
  EXPECT_EQ(r.body["perception"]["detector"], "mmdet3d");
  EXPECT_EQ(r.body["perception"]["parameters"]["score_threshold"], 0.3);
  EXPECT_EQ(r.body["perception"]["parameters"]["objects"], 3);
  const Reply distance = post(client, "/v1/scenes/scene0002_00/tools/distance",
                              json{{"class_a", "chair_1"}, {"class_b", "chair_2"}});
  ASSERT_EQ(distance.status, 200) << distance.raw;
  EXPECT_NEAR(distance.body["result"]["distance"].get<double>(), 1.4, 1e-9);  // centres 2 m apart, 0.6 m wide
  // The native graph keeps the provenance, so a PUT of it stays "detected".
  const Reply graph = get(client, "/v1/scenes/scene0002_00/graph");
  ASSERT_EQ(graph.status, 200) << graph.raw;
  EXPECT_EQ(graph.body["perception"]["setting"], "detected");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graft::testing
