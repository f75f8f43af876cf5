// POST /mcp through the real graft-server binary: the official MCP TypeScript
// SDK connects, lists the tools, checks each inputSchema against the REST
// operation in openapi.yaml and calls every tool (openapi/mcp_check.mjs); and
// raw JSON-RPC exchanges show what each malformed or unexpected message gets.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>

#include "fixtures.h"
#include "http_helpers.h"
#include "node_tooling.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const fs::path kOpenApiDir = GRAFT_OPENAPI_DIR;
const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

class McpTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("mcp"));
    server_ = start_ready_server(GRAFT_CONFIG_FILE, kSampleScene, *dir_).release();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }

  Reply rpc(const std::string& body, const httplib::Headers& headers = {}) {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(30, 0);
    return to_reply(client.Post("/mcp", headers, body, "application/json"));
  }
  Reply rpc(const json& message, const httplib::Headers& headers = {}) { return rpc(message.dump(), headers); }

  static json request(const std::string& method, json params = json::object(), json id = 1) {
    return {{"jsonrpc", "2.0"}, {"id", std::move(id)}, {"method", method}, {"params", std::move(params)}};
  }
  static json call(const std::string& tool, json arguments) {
    return request("tools/call", {{"name", tool}, {"arguments", std::move(arguments)}});
  }

  static fs::path* dir_;
  static ServerProcess* server_;
};
fs::path* McpTest::dir_ = nullptr;
ServerProcess* McpTest::server_ = nullptr;

TEST_F(McpTest, TheOfficialTypeScriptSdkListsAndCallsEveryTool) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "@modelcontextprotocol/sdk", "yaml");
  std::string output;
  const int status = run_node((kOpenApiDir / "mcp_check.mjs").string() + " http://127.0.0.1:" +
                                  std::to_string(server_->port()) + " " + (kOpenApiDir / "openapi.yaml").string(),
                              output);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("MCP check passed"), std::string::npos) << output;
}

TEST_F(McpTest, InitializeNegotiatesTheProtocolVersion) {
  const Reply current = rpc(request("initialize", {{"protocolVersion", "2025-06-18"}, {"capabilities", json::object()}}));
  ASSERT_EQ(current.status, 200) << current.raw;
  EXPECT_EQ(current.body["result"]["protocolVersion"], "2025-06-18");
  EXPECT_EQ(current.body["result"]["serverInfo"]["name"], "graft-server");
  EXPECT_TRUE(current.body["result"]["capabilities"].contains("tools"));
  const Reply older = rpc(request("initialize", {{"protocolVersion", "2025-03-26"}}));
  EXPECT_EQ(older.body["result"]["protocolVersion"], "2025-03-26") << "a supported older version is kept";
  const Reply unknown = rpc(request("initialize", {{"protocolVersion", "2030-01-01"}}));
  EXPECT_EQ(unknown.body["result"]["protocolVersion"], "2025-06-18") << "otherwise the server offers its own";
  const Reply not_a_string = rpc(request("initialize", {{"protocolVersion", 20250618}}));
  EXPECT_EQ(not_a_string.body["result"]["protocolVersion"], "2025-06-18") << not_a_string.raw;
}

TEST_F(McpTest, ToolResultsAndToolFailures) {
  const Reply count = rpc(call("count", {{"scene_id", "apartment"}, {"class", "chair"}}));
  ASSERT_EQ(count.status, 200) << count.raw;
  const json& result = count.body["result"];
  EXPECT_EQ(result["isError"], false);
  EXPECT_EQ(result["structuredContent"]["result"]["classes"][0]["count"], 5);
  EXPECT_EQ(json::parse(result["content"][0]["text"].get<std::string>()), result["structuredContent"]);
  // The scene's version travels with the result, as on the REST route.
  httplib::Client rest("127.0.0.1", server_->port());
  EXPECT_EQ(result["structuredContent"]["scene_version"], get(rest, "/v1/scenes/apartment").body["version"]);

  const Reply bev = rpc(call("bev_route", {{"scene_id", "apartment"}, {"start", "sofa"}, {"facing", "tv"},
                                           {"target", "refrigerator"}}));
  ASSERT_EQ(bev.status, 200) << bev.raw;
  const json& image = bev.body["result"]["content"][0];
  EXPECT_EQ(image["type"], "image");
  EXPECT_EQ(image["mimeType"], "image/png");
  EXPECT_FALSE(bev.body["result"]["structuredContent"]["image"].contains("base64")) << "the PNG is sent once";

  // A route's refusal is the tool's result, with the route's status and message.
  const Reply bad_argument = rpc(call("count", {{"scene_id", "apartment"}, {"class", 7}}));
  EXPECT_EQ(bad_argument.body["result"]["isError"], true) << bad_argument.raw;
  EXPECT_NE(bad_argument.body["result"]["content"][0]["text"].get<std::string>().find("400"), std::string::npos);
  EXPECT_EQ(bad_argument.body["result"]["structuredContent"]["error"]["details"]["field"], "/class");
  const Reply no_scene = rpc(call("distance", {{"class_a", "sofa"}, {"class_b", "tv"}}));
  EXPECT_EQ(no_scene.body["result"]["isError"], true) << no_scene.raw;
  const Reply slash = rpc(call("count", {{"scene_id", "../etc"}, {"class", "chair"}}));
  EXPECT_EQ(slash.body["result"]["isError"], true) << "a scene id cannot reach another route: " << slash.raw;
  const Reply get_with_arguments = rpc(call("list_scenes", {{"surprise", 1}}));
  EXPECT_EQ(get_with_arguments.body["result"]["isError"], true) << get_with_arguments.raw;
}

TEST_F(McpTest, ProtocolErrorsAreJsonRpcErrors) {
  const Reply parse = rpc(std::string("{not json"));
  EXPECT_EQ(parse.status, 400);
  EXPECT_EQ(parse.body["error"]["code"], -32700);
  EXPECT_TRUE(parse.body["id"].is_null());

  const Reply not_rpc = rpc(json{{"hello", "world"}});
  EXPECT_EQ(not_rpc.body["error"]["code"], -32600) << not_rpc.raw;
  const Reply numeric_version = rpc(json{{"jsonrpc", 2}, {"id", 1}, {"method", "ping"}});
  EXPECT_EQ(numeric_version.body["error"]["code"], -32600) << "a JSON-RPC error, not the REST shape: "
                                                            << numeric_version.raw;
  const Reply bad_id = rpc(json{{"jsonrpc", "2.0"}, {"id", json::array()}, {"method", "ping"}});
  EXPECT_EQ(bad_id.body["error"]["code"], -32600) << bad_id.raw;
  const Reply unknown_method = rpc(request("resources/list"));
  EXPECT_EQ(unknown_method.body["error"]["code"], -32601) << unknown_method.raw;
  EXPECT_EQ(unknown_method.body["id"], 1);
  const Reply unknown_tool = rpc(call("teleport", json::object()));
  EXPECT_EQ(unknown_tool.body["error"]["code"], -32602) << unknown_tool.raw;
  const Reply no_name = rpc(request("tools/call", {{"arguments", json::object()}}));
  EXPECT_EQ(no_name.body["error"]["code"], -32602) << no_name.raw;
  const Reply bad_arguments = rpc(request("tools/call", {{"name", "count"}, {"arguments", "chair"}}));
  EXPECT_EQ(bad_arguments.body["error"]["code"], -32602) << bad_arguments.raw;

  const Reply version = rpc(request("ping"), {{"MCP-Protocol-Version", "1999-01-01"}});
  EXPECT_EQ(version.status, 400) << "an unsupported negotiated version is refused";
}

// Hostile bodies meet the one bounded reader before any JSON-RPC is read:
// each is a -32700 parse error (HTTP 400) naming what the reader refused, and
// the server goes on serving.
TEST_F(McpTest, HostileBodiesAreParseErrorsFromTheBoundedReader) {
  const std::string deep = std::string(60000, '[') + std::string(60000, ']');
  const std::string long_string = R"({"jsonrpc":"2.0","id":1,"method":")" + std::string(1000000, 'a') + "\"}";
  const struct {
    const char* what;
    std::string body;
    const char* problem;
  } cases[] = {
      {"nested 60,000 deep", deep, "nested deeper than 64 levels"},
      {"a 1 MB string", long_string, "string longer than 65536 bytes"},
      {"NaN", R"({"jsonrpc":"2.0","id":NaN,"method":"ping"})", "invalid JSON"},
      {"1e400", R"({"jsonrpc":"2.0","id":1e400,"method":"ping"})", "number is not finite"},
      {"invalid UTF-8", "{\"jsonrpc\":\"2.0\",\"id\":1,\"method\":\"\xff\"}", "invalid JSON"},
      {"trailing garbage", R"({"jsonrpc":"2.0","id":1,"method":"ping"} x)", "invalid JSON"},
  };
  for (const auto& c : cases) {
    const Reply reply = rpc(c.body);
    EXPECT_EQ(reply.status, 400) << c.what;
    EXPECT_EQ(reply.body["error"]["code"], -32700) << c.what << ": " << reply.raw.substr(0, 300);
    EXPECT_NE(reply.body["error"]["message"].get<std::string>().find(c.problem), std::string::npos)
        << c.what << ": " << reply.raw.substr(0, 300);
  }
  EXPECT_EQ(rpc(request("ping")).body["result"], json::object()) << "still serving";
}

TEST_F(McpTest, NotificationsBatchesAndGet) {
  const Reply notification = rpc(json{{"jsonrpc", "2.0"}, {"method", "notifications/initialized"}});
  EXPECT_EQ(notification.status, 202);
  EXPECT_TRUE(notification.raw.empty());
  const Reply client_response = rpc(json{{"jsonrpc", "2.0"}, {"id", 9}, {"result", json::object()}});
  EXPECT_EQ(client_response.status, 202) << "a response from the client needs no answer";

  // Batches (removed in 2025-06-18) are refused whole, none of their calls run.
  const Reply batch = rpc(json::array({request("ping", json::object(), "a"),
                                       {{"jsonrpc", "2.0"}, {"method", "notifications/initialized"}},
                                       request("tools/list", json::object(), "b")}));
  EXPECT_EQ(batch.status, 400) << batch.raw;
  EXPECT_EQ(batch.body["error"]["code"], -32600) << batch.raw;
  EXPECT_NE(batch.body["error"]["message"].get<std::string>().find("batches are not accepted"), std::string::npos);
  EXPECT_EQ(rpc(json::array()).body["error"]["code"], -32600) << "an empty batch too";

  httplib::Client client("127.0.0.1", server_->port());
  const Reply get_stream = get(client, "/mcp");
  EXPECT_EQ(get_stream.status, 405) << "no server-initiated stream is offered";
  EXPECT_EQ(get_stream.allow, "POST, OPTIONS");
}

// With inbound API keys, /mcp needs one like every REST route (the front door
// checks it once; the tools' in-process requests then run unchecked).
TEST(McpKeys, TheEndpointNeedsTheKeyItsToolsNeed) {
  const fs::path dir = make_temp_dir("mcp_keys");
  const auto server = start_ready_server(write_keyed_config(dir, "mcp-test-key"), kSampleScene, dir);
  httplib::Client client("127.0.0.1", server->port());
  const std::string count = json{{"jsonrpc", "2.0"}, {"id", 1}, {"method", "tools/call"},
                                 {"params", {{"name", "count"}, {"arguments", {{"scene_id", "apartment"}, {"class", "chair"}}}}}}
                                .dump();
  expect_error(to_reply(client.Post("/mcp", count, "application/json")), 401, "authentication_error", "API key");
  const Reply keyed = to_reply(client.Post("/mcp", {{"Authorization", "Bearer mcp-test-key"}}, count, "application/json"));
  ASSERT_EQ(keyed.status, 200) << keyed.raw;
  EXPECT_EQ(keyed.body["result"]["isError"], false) << keyed.raw;
  EXPECT_EQ(keyed.body["result"]["structuredContent"]["result"]["classes"][0]["count"], 5);
}

}  // namespace
}  // namespace graft::testing
