// Who may call the real graft-server binary, and what every reply carries:
// inbound API keys (server.api_keys_env / api_keys_file), the start-up rule
// for addresses other than loopback, the Host allow-list, CORS and X-Request-Id
// (kept, replaced or generated; returned, logged and forwarded to the real mock
// model). Each refusal is checked for its status, the one error shape and the
// headers a client needs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <set>

#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";
const std::regex kGeneratedId("[0-9a-f]{32}");

// The variable the tests put keys in; never set outside a test.
constexpr const char* kKeysVariable = "GRAFT_TEST_INBOUND_KEYS";

struct Started {
  fs::path dir;
  std::unique_ptr<ServerProcess> server;
};

// The server section patched with `server_settings` (and other sections with
// `patch`), started and waited for.
Started start(const json& server_settings, const std::vector<std::string>& extra_args = {},
              json patch = json::object()) {
  Started s;
  s.dir = make_temp_dir("access_policy");
  patch["server"] = server_settings;
  write_config(s.dir / "graft.json", patch);
  std::vector<std::string> args = {GRAFT_SERVER_BINARY, "--config", (s.dir / "graft.json").string(),
                                   "--scenes", kSampleScene, "--port", "0"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  s.server = std::make_unique<ServerProcess>(args, s.dir / "server.log");
  httplib::Client client("127.0.0.1", s.server->port());
  EXPECT_TRUE(wait_until_ready(client)) << s.server->log();  // /ready needs no key and takes any Host
  return s;
}

// The config patch that points the model section at `mock`.
json model_at(const mock_model::MockProcess& mock) {
  return {{"model", {{"base_url", mock.base_url()}, {"api_key_env", "GRAFT_TEST_UNSET_KEY"}}}};
}

httplib::Result get(int port, const std::string& path, const httplib::Headers& headers = {}) {
  httplib::Client client("127.0.0.1", port);
  return client.Get(path.c_str(), headers);
}

void expect_unauthorized(const httplib::Result& result, const std::string& needle) {
  ASSERT_TRUE(result);
  expect_error(to_reply(result), 401, "authentication_error", needle);
  EXPECT_EQ(result->get_header_value("WWW-Authenticate").rfind("Bearer", 0), 0u);
  EXPECT_FALSE(result->get_header_value("X-Request-Id").empty());
}

class InboundKeys : public ::testing::Test {
 protected:
  void SetUp() override {
    ::setenv(kKeysVariable, " alpha-key-0001 , ,beta-key-0002,", 1);
    dir_ = make_temp_dir("keys_file");
    std::ofstream(dir_ / "keys.txt") << "\n   gamma-key-0003  \n\n";
    started_ = start({{"api_keys_env", kKeysVariable}, {"api_keys_file", (dir_ / "keys.txt").string()}});
  }
  void TearDown() override { ::unsetenv(kKeysVariable); }
  int port() const { return started_.server->port(); }

  fs::path dir_;
  Started started_;
};

TEST_F(InboundKeys, ProbesNeedNoKey) {
  EXPECT_EQ(get(port(), "/health")->status, 200);
  EXPECT_EQ(get(port(), "/ready")->status, 200);
}

TEST_F(InboundKeys, EveryOtherRouteNeedsOneOfTheKeys) {
  expect_unauthorized(get(port(), "/v1/scenes"), "an API key is required");
  expect_unauthorized(get(port(), "/metrics"), "an API key is required");
  expect_unauthorized(get(port(), "/v2/no-such-route"), "an API key is required");
  httplib::Client client("127.0.0.1", port());
  expect_unauthorized(client.Post("/v1/answer", R"({"scene_id":"apartment","question":"How many chairs?"})",
                                  "application/json"),
                      "an API key is required");

  // Wrong keys, near misses and other schemes.
  for (const std::string authorization :
       {"Bearer wrong", "Bearer alpha-key-000", "Bearer alpha-key-00011", "Bearer ALPHA-KEY-0001",
        "Bearer alpha-key-0001,beta-key-0002"}) {
    expect_unauthorized(get(port(), "/v1/scenes", {{"Authorization", authorization}}), "not valid");
  }
  for (const std::string authorization : {"Basic YWxwaGE6a2V5", "Bearer", "Bearer a b", "alpha-key-0001"}) {
    expect_unauthorized(get(port(), "/v1/scenes", {{"Authorization", authorization}}), "not one 'Bearer <key>'");
  }

  // Each key, from either source, in any case of the scheme.
  for (const std::string authorization :
       {"Bearer alpha-key-0001", "Bearer beta-key-0002", "Bearer gamma-key-0003", "bearer gamma-key-0003"}) {
    EXPECT_EQ(get(port(), "/v1/scenes", {{"Authorization", authorization}})->status, 200) << authorization;
  }
  EXPECT_EQ(get(port(), "/metrics", {{"Authorization", "Bearer beta-key-0002"}})->status, 200);
  // A known route still answers 404/405 behind the key.
  EXPECT_EQ(get(port(), "/v1/scenes/nowhere", {{"Authorization", "Bearer beta-key-0002"}})->status, 404);
}

// Without a valid key no body rule is told: each bad body gets the 401 that
// the same body with a key would have got a 413 or 415 for.
TEST_F(InboundKeys, TheKeyIsCheckedBeforeAnyRuleOfTheBody) {
  struct Case {
    const char* what;
    std::string head_lines;
    int status_with_key;
  };
  const std::string json_body = R"({"scene_id":"apartment","question":"How many chairs?"})";
  const std::vector<Case> cases = {
      {"text/plain", "Content-Type: text/plain\r\nContent-Length: 5\r\n\r\nhello", 415},
      {"Content-Encoding br", "Content-Type: application/json\r\nContent-Encoding: br\r\nContent-Length: " +
                                  std::to_string(json_body.size()) + "\r\n\r\n" + json_body, 415},
      {"2 MB body", "Content-Type: application/json\r\nContent-Length: 2097152\r\n\r\n{", 413},
      {"form body", "Content-Type: application/x-www-form-urlencoded\r\nContent-Length: 3\r\n\r\na=1", 415},
      {"chunked text", "Content-Type: text/plain\r\nTransfer-Encoding: chunked\r\n\r\n1\r\na\r\n0\r\n\r\n", 415},
  };
  for (const Case& c : cases) {
    for (const std::string key : {"", "Authorization: Bearer wrong\r\n"}) {
      const std::string reply = raw_exchange(
          port(), "POST /v1/answer HTTP/1.1\r\nHost: 127.0.0.1\r\n" + key + c.head_lines, 10);
      EXPECT_EQ(reply.rfind("HTTP/1.1 401", 0), 0u) << c.what << (key.empty() ? "" : " (wrong key)") << ": " << reply;
      EXPECT_EQ(reply.find("server.body_limit_bytes"), std::string::npos) << c.what << ": " << reply;
      EXPECT_EQ(reply.find("must be JSON"), std::string::npos) << "the 401 names no media type rule: " << reply;
      EXPECT_EQ(reply.find("not supported"), std::string::npos) << "nor a coding rule: " << reply;
    }
    const std::string keyed = raw_exchange(
        port(), "POST /v1/answer HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer beta-key-0002\r\n" + c.head_lines, 10);
    EXPECT_EQ(keyed.rfind("HTTP/1.1 " + std::to_string(c.status_with_key), 0), 0u) << c.what << " with the key: " << keyed;
  }
  // A read with a coding it cannot have is no exception.
  const std::string coded_get =
      raw_exchange(port(), "GET /v1/scenes HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Encoding: br\r\n\r\n", 10);
  EXPECT_EQ(coded_get.rfind("HTTP/1.1 401", 0), 0u) << coded_get;
  // Probes stay open whatever they carry.
  EXPECT_EQ(get(port(), "/health")->status, 200);
}

TEST_F(InboundKeys, PreflightsNeedNoKey) {
  httplib::Client client("127.0.0.1", port());
  const auto result = client.Options("/v1/answer");
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 204);
  EXPECT_EQ(result->get_header_value("Allow"), "POST, OPTIONS");
}

TEST_F(InboundKeys, NoKeyReachesTheLogOrThePrintedConfig) {
  get(port(), "/v1/scenes", {{"Authorization", "Bearer alpha-key-0001"}});
  get(port(), "/v1/scenes", {{"Authorization", "Bearer not-a-key-9999"}});
  ASSERT_EQ(started_.server->stop(SIGTERM, 20), 0);
  const std::string log = started_.server->log();
  EXPECT_NE(log.find("GET /v1/scenes 200"), std::string::npos) << log;
  EXPECT_NE(log.find("GET /v1/scenes 401"), std::string::npos) << log;
  EXPECT_NE(log.find("3 inbound API key(s) loaded"), std::string::npos) << log;
  for (const char* secret : {"alpha-key-0001", "beta-key-0002", "gamma-key-0003", "not-a-key-9999"})
    EXPECT_EQ(log.find(secret), std::string::npos) << secret << " reached the log:\n" << log;

  std::string out, err;
  ASSERT_EQ(run_to_exit({GRAFT_SERVER_BINARY, "--config", (started_.dir / "graft.json").string(), "--print-config"},
                        out, err, 30),
            0);
  EXPECT_NE(out.find(kKeysVariable), std::string::npos) << out;  // the variable's name, not its value
  for (const char* secret : {"alpha-key-0001", "beta-key-0002", "gamma-key-0003"})
    EXPECT_EQ(out.find(secret), std::string::npos) << out;
}

// Start-up refusals: exit code 2 with a message, never an abort.
int start_up_exit(const json& server_settings, std::string& err, const std::vector<std::string>& extra = {}) {
  const fs::path dir = make_temp_dir("access_policy_start");
  write_config(dir / "graft.json", {{"server", server_settings}});
  std::vector<std::string> args = {GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(),
                                   "--scenes", kSampleScene, "--port", "0"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::string out;
  return run_to_exit(args, out, err, 30);
}

TEST(InboundKeysStartUp, AnUnreadableKeyFileStopsStartUpNamingIt) {
  std::string err;
  EXPECT_EQ(start_up_exit({{"api_keys_file", "/nonexistent/graft-keys.txt"}}, err), 2);
  EXPECT_NE(err.find("/nonexistent/graft-keys.txt (server.api_keys_file): cannot open the file"), std::string::npos)
      << err;
  EXPECT_EQ(err.find("terminate"), std::string::npos) << err;
}

TEST(InboundKeysStartUp, AKeyABearerTokenCannotCarryIsRefusedByLineNotByValue) {
  const fs::path dir = make_temp_dir("bad_key");
  std::ofstream(dir / "keys.txt") << "good-key-0001\nhas inner-space\n";
  std::string err;
  EXPECT_EQ(start_up_exit({{"api_keys_file", (dir / "keys.txt").string()}}, err), 2);
  EXPECT_NE(err.find("line 2: a key may hold only visible ASCII"), std::string::npos) << err;
  EXPECT_EQ(err.find("inner-space"), std::string::npos) << err;
}

TEST(InboundKeysStartUp, AnAddressOtherThanLoopbackNeedsKeysOrTheExplicitOptOut) {
  std::string err;
  EXPECT_EQ(start_up_exit({{"api_keys_env", "GRAFT_TEST_UNSET_KEYS"}}, err, {"--host", "0.0.0.0"}), 2);
  EXPECT_NE(err.find("refusing to serve on 0.0.0.0"), std::string::npos) << err;
  EXPECT_NE(err.find("server.allow_unauthenticated"), std::string::npos) << err;

  // Opted out: it serves, and says so.
  Started open = start({{"allow_unauthenticated", true}}, {"--host", "0.0.0.0"});
  EXPECT_EQ(get(open.server->port(), "/v1/scenes")->status, 200);
  ASSERT_EQ(open.server->stop(SIGTERM, 20), 0);
  EXPECT_NE(open.server->log().find("WARNING: no inbound API keys"), std::string::npos) << open.server->log();

  // With a key it serves without the opt-out, and any Host is allowed there.
  ::setenv(kKeysVariable, "delta-key-0004", 1);
  Started keyed = start({{"api_keys_env", kKeysVariable}}, {"--host", "0.0.0.0"});
  ::unsetenv(kKeysVariable);
  EXPECT_EQ(get(keyed.server->port(), "/v1/scenes", {{"Authorization", "Bearer delta-key-0004"},
                                                     {"Host", "graft.example.org"}})->status,
            200);
  expect_unauthorized(get(keyed.server->port(), "/v1/scenes"), "an API key is required");
}

TEST(InboundKeysStartUp, NoKeysOnLoopbackServesOpenlyAndSaysSo) {
  Started s = start({{"api_keys_env", "GRAFT_TEST_UNSET_KEYS"}});
  EXPECT_EQ(get(s.server->port(), "/v1/scenes", {{"Authorization", "Bearer anything"}})->status, 200);
  ASSERT_EQ(s.server->stop(SIGTERM, 20), 0);
  EXPECT_NE(s.server->log().find("server.api_keys_env names GRAFT_TEST_UNSET_KEYS, which is unset or empty"),
            std::string::npos)
      << s.server->log();
}

// ------------------------------------------------------------------ Host --

int status_with_host(int port, const std::string& path, const std::string& host) {
  const auto result = get(port, path, {{"Host", host}});
  return result ? result->status : 0;
}

TEST(HostAllowList, OnLoopbackByDefaultOnlyLoopbackNamesAreAnswered) {
  Started s = start(json::object());
  const int port = s.server->port();
  for (const std::string& host : std::vector<std::string>{"127.0.0.1", "localhost", "LOCALHOST:8080", "[::1]:" + std::to_string(port)})
    EXPECT_EQ(status_with_host(port, "/v1/scenes", host), 200) << host;
  const auto refused = get(port, "/v1/scenes", {{"Host", "rebound.attacker.example:" + std::to_string(port)}});
  ASSERT_TRUE(refused);
  expect_error(to_reply(refused), 400, "invalid_request_error", "server.allowed_hosts");
  EXPECT_EQ(to_reply(refused).body["error"]["details"]["host"], "rebound.attacker.example:" + std::to_string(port));
  EXPECT_FALSE(refused->get_header_value("X-Request-Id").empty());
  // A loopback name followed by anything but a numeric port is no host at all.
  for (const std::string host : {"[::1]evil", "localhost:abc", "localhost:99999", "127.0.0.1:80:80", "[::1", "[evil]",
                                 "localhost:+80", "local host", "localhost@evil.example"})
    EXPECT_EQ(status_with_host(port, "/v1/scenes", host), 400) << host;
  EXPECT_EQ(status_with_host(port, "/v1/scenes", "localhost:"), 200) << "RFC 3986 allows an empty port";
  // Probes use the pod's address as Host.
  EXPECT_EQ(status_with_host(port, "/health", "10.1.2.3:8080"), 200);
  EXPECT_EQ(status_with_host(port, "/ready", "10.1.2.3:8080"), 200);
}

TEST(HostAllowList, ListedNamesAndDomainsOnly) {
  Started s = start({{"allowed_hosts", {"graft.example.org", ".svc.cluster.local"}}});
  const int port = s.server->port();
  for (const std::string host :
       {"graft.example.org", "GRAFT.example.org:443", "graft.default.svc.cluster.local", "svc.cluster.local:80"})
    EXPECT_EQ(status_with_host(port, "/v1/scenes", host), 200) << host;
  for (const std::string host : {"127.0.0.1", "example.org", "evilsvc.cluster.local", "graft.example.org.evil"})
    EXPECT_EQ(status_with_host(port, "/v1/scenes", host), 400) << host;
}

TEST(HostAllowList, AStarAnswersAnyHost) {
  Started s = start({{"allowed_hosts", {"*"}}});
  EXPECT_EQ(status_with_host(s.server->port(), "/v1/scenes", "anything.example"), 200);
}

// ------------------------------------------------------------------ CORS --

const std::string kApp = "https://app.example";

TEST(Cors, OffByDefault) {
  Started s = start(json::object());
  const auto plain = get(s.server->port(), "/v1/scenes", {{"Origin", kApp}});
  ASSERT_TRUE(plain);
  EXPECT_EQ(plain->status, 200);
  EXPECT_FALSE(plain->has_header("Access-Control-Allow-Origin"));
  EXPECT_FALSE(plain->has_header("Vary"));

  httplib::Client client("127.0.0.1", s.server->port());
  const auto preflight =
      client.Options("/v1/answer", {{"Origin", kApp}, {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 204);
  EXPECT_EQ(preflight->get_header_value("Allow"), "POST, OPTIONS");
  EXPECT_FALSE(preflight->has_header("Access-Control-Allow-Origin"));
  EXPECT_FALSE(preflight->has_header("Access-Control-Allow-Methods"));
}

TEST(Cors, OptionsAnswersEveryKnownPathAndOnlyThose) {
  Started s = start(json::object());
  httplib::Client client("127.0.0.1", s.server->port());
  const auto scene = client.Options("/v1/scenes/apartment");
  ASSERT_TRUE(scene);
  EXPECT_EQ(scene->status, 204);
  EXPECT_EQ(scene->get_header_value("Allow"), "GET, PUT, DELETE, OPTIONS");
  EXPECT_TRUE(scene->body.empty());
  const auto unknown = client.Options("/v2/nothing");
  ASSERT_TRUE(unknown);
  expect_error(to_reply(unknown), 404, "not_found_error", "no route for OPTIONS /v2/nothing");
  // The 405 lists OPTIONS among the path's methods.
  const auto wrong = client.Delete("/v1/scenes");
  ASSERT_TRUE(wrong);
  EXPECT_EQ(wrong->status, 405);
  EXPECT_EQ(wrong->get_header_value("Allow"), "GET, OPTIONS");
}

TEST(Cors, AListedOriginGetsItsHeadersOthersNone) {
  Started s = start({{"cors_allowed_origins", {kApp, "http://localhost:5173"}}});
  httplib::Client client("127.0.0.1", s.server->port());

  const auto allowed = client.Get("/v1/scenes", {{"Origin", kApp}});
  ASSERT_TRUE(allowed);
  EXPECT_EQ(allowed->get_header_value("Access-Control-Allow-Origin"), kApp);
  EXPECT_EQ(allowed->get_header_value("Vary"), "Origin");
  EXPECT_EQ(allowed->get_header_value("Access-Control-Expose-Headers"), "X-Request-Id, Retry-After");
  // Errors too, so the page can read why.
  const auto missing = client.Get("/v1/scenes/nowhere", {{"Origin", "http://localhost:5173"}});
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(missing->get_header_value("Access-Control-Allow-Origin"), "http://localhost:5173");

  for (const std::string origin : {"https://evil.example", "https://app.example.evil", "http://app.example",
                                    "https://app.example/", "null"}) {
    const auto other = client.Get("/v1/scenes", {{"Origin", origin}});
    ASSERT_TRUE(other);
    EXPECT_EQ(other->status, 200);
    EXPECT_FALSE(other->has_header("Access-Control-Allow-Origin")) << origin;
    EXPECT_EQ(other->get_header_value("Vary"), "Origin") << origin;
  }

  const auto preflight = client.Options(
      "/v1/answer", {{"Origin", kApp}, {"Access-Control-Request-Method", "POST"},
                     {"Access-Control-Request-Headers", "authorization, content-type"}});
  ASSERT_TRUE(preflight);
  EXPECT_EQ(preflight->status, 204);
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Origin"), kApp);
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Methods"), "POST, OPTIONS");
  EXPECT_EQ(preflight->get_header_value("Access-Control-Allow-Headers"), "Authorization, Content-Type, X-Request-Id");
  EXPECT_EQ(preflight->get_header_value("Access-Control-Max-Age"), "600");

  const auto refused = client.Options("/v1/answer", {{"Origin", "https://evil.example"},
                                                     {"Access-Control-Request-Method", "POST"}});
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 204);
  EXPECT_FALSE(refused->has_header("Access-Control-Allow-Origin"));
  EXPECT_FALSE(refused->has_header("Access-Control-Allow-Methods"));
}

// What a web page can send cross-origin without a preflight (text/plain,
// forms) never reaches the model.
TEST(Cors, ASimpleCrossOriginPostCannotSpendModelTime) {
  mock_model::MockProcess mock;
  mock.set_default({{"text", "A"}});
  Started s = start(json::object(), {}, model_at(mock));
  httplib::Client client("127.0.0.1", s.server->port());
  const std::string question =
      R"({"scene_id":"apartment","backbone":"mllm","question":"How many chair(s) are in this room?"})";
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"}) {
    const auto result = client.Post("/v1/answer", {{"Origin", "https://evil.example"}}, question, type);
    ASSERT_TRUE(result);
    expect_error(to_reply(result), 415, "unsupported_media_type_error", "must be JSON");
    EXPECT_FALSE(result->get_header_value("X-Request-Id").empty());
  }
  EXPECT_EQ(mock.chat_requests().size(), 0u);
}

// ------------------------------------------------------------ request ids --

TEST(RequestIds, KeptWhenAcceptableElseGenerated) {
  Started s = start(json::object());
  const int port = s.server->port();
  const auto kept = get(port, "/v1/scenes", {{"X-Request-Id", "client-trace:42/a"}});
  EXPECT_EQ(kept->get_header_value("X-Request-Id"), "client-trace:42/a");
  const std::string longest(128, 'x');
  EXPECT_EQ(get(port, "/health", {{"X-Request-Id", longest}})->get_header_value("X-Request-Id"), longest);

  std::set<std::string> generated;
  for (const std::string& bad : {std::string(129, 'x'), std::string("has space"), std::string("caf\xc3\xa9"),
                                 std::string("")}) {
    const auto replaced = get(port, "/health", {{"X-Request-Id", bad}});
    const std::string id = replaced->get_header_value("X-Request-Id");
    EXPECT_TRUE(std::regex_match(id, kGeneratedId)) << "'" << bad << "' -> '" << id << "'";
    generated.insert(id);
  }
  for (int i = 0; i < 4; ++i) generated.insert(get(port, "/health")->get_header_value("X-Request-Id"));
  EXPECT_EQ(generated.size(), 8u) << "generated ids repeat";
}

TEST(RequestIds, OnEveryReplyAndInTheLog) {
  Started s = start(json::object());
  const int port = s.server->port();
  httplib::Client client("127.0.0.1", port);
  const std::vector<std::pair<int, httplib::Result>> replies = [&] {
    std::vector<std::pair<int, httplib::Result>> out;
    out.emplace_back(404, client.Get("/v2/missing", {{"X-Request-Id", "id-404"}}));
    out.emplace_back(405, client.Delete("/health", {{"X-Request-Id", "id-405"}}));
    out.emplace_back(400, client.Post("/v1/scenes/apartment/tools/count", {{"X-Request-Id", "id-400"}}, "{",
                                      "application/json"));
    out.emplace_back(415, client.Post("/v1/scenes/apartment/tools/count", {{"X-Request-Id", "id-415"}}, "x",
                                      "text/plain"));
    return out;
  }();
  for (const auto& [status, result] : replies) {
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, status);
    EXPECT_EQ(result->get_header_value("X-Request-Id"), "id-" + std::to_string(status));
  }
  ASSERT_EQ(s.server->stop(SIGTERM, 20), 0);
  const std::string log = s.server->log();
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(GET /v2/missing 404 \d+\.\d{3}ms id-404\n)"))) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex(R"(POST /v1/scenes/apartment/tools/count 415 \d+\.\d{3}ms id-415\n)")))
      << log;
}

TEST(RequestIds, ForwardedToTheModelWithEveryCall) {
  mock_model::MockProcess mock;
  mock.set_default({{"text", "C"}});
  Started s = start(json::object(), {}, model_at(mock));
  httplib::Client client("127.0.0.1", s.server->port());
  client.set_read_timeout(30, 0);
  const json question = {{"scene_id", "apartment"},
                         {"backbone", "mllm"},
                         {"question", "How many chair(s) are in this room?"}};
  const auto given = client.Post("/v1/answer", {{"X-Request-Id", "trace-answer-7"}}, question.dump(), "application/json");
  ASSERT_TRUE(given);
  ASSERT_EQ(given->status, 200) << given->body;
  const auto generated = client.Post("/v1/answer", question.dump(), "application/json");
  ASSERT_TRUE(generated);
  ASSERT_EQ(generated->status, 200) << generated->body;

  const json chats = mock.chat_requests();
  ASSERT_EQ(chats.size(), 2u);
  EXPECT_EQ(chats[0]["headers"].value("x-request-id", ""), "trace-answer-7");
  EXPECT_EQ(chats[1]["headers"].value("x-request-id", ""), generated->get_header_value("X-Request-Id"));
}

}  // namespace
}  // namespace graft::testing
