// The operation catalog (server/operations.h) is the only list of operations:
// the served OpenAPI document holds exactly its operations, with the same
// method, path, security, request bodies (presence, media types, schemas)
// and success replies (statuses, media types, schemas)
// (openapi/catalog_check.mjs);
// the real binary's MCP tools/list and GET /v1/tools are the catalog's; the
// functions the model may route a question to are each one operation's; and
// a limit set in the config reaches the schemas.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>

#include "answer/module_call.h"
#include "catalog_json.h"
#include "wire/wire.h"
#include "config.h"
#include "fixtures.h"
#include "http_helpers.h"
#include "node_tooling.h"
#include "operations.h"
#include "routes.h"
#include "server_process.h"
#include "tools/tools.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
namespace srv = graft::server;

const fs::path kOpenApiDir = GRAFT_OPENAPI_DIR;
const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

json mcp_tools_of(const srv::Catalog& catalog) {
  json tools = json::array();
  for (const srv::Operation& op : catalog.operations()) {
    if (op.mcp_tool) tools.push_back({{"name", op.name}, {"description", op.description}, {"inputSchema", op.mcp_input_schema()}});
  }
  return tools;
}

json list_mcp_tools(const ServerProcess& server) {
  httplib::Client client("127.0.0.1", server.port());
  const json message = {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "tools/list"}, {"params", json::object()}};
  const Reply reply = to_reply(client.Post("/mcp", message.dump(), "application/json"));
  EXPECT_EQ(reply.status, 200) << reply.raw;
  return reply.body["result"]["tools"];
}

// openapi/catalog_check.mjs on what `server` serves at /openapi.yaml.
void expect_openapi_matches(const ServerProcess& server, const srv::Catalog& catalog, const fs::path& dir) {
  httplib::Client client("127.0.0.1", server.port());
  const Reply served = to_reply(client.Get("/openapi.yaml"));
  ASSERT_EQ(served.status, 200);
  const fs::path spec = dir / "served-openapi.yaml";
  const fs::path listed = dir / "catalog.json";
  {
    std::ofstream(spec, std::ios::binary) << served.raw;
    std::ofstream(listed) << catalog_json(catalog).dump(2);
  }
  std::string output;
  const int status =
      run_node((kOpenApiDir / "catalog_check.mjs").string() + " " + listed.string() + " " + spec.string(), output);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("catalog check passed"), std::string::npos) << output;
}

class CatalogTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("catalog"));
    server_ = start_ready_server(GRAFT_CONFIG_FILE, kSampleScene, *dir_).release();
    catalog_ = new InProcessCatalog(GRAFT_CONFIG_FILE);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete catalog_;
    delete dir_;
  }
  static fs::path* dir_;
  static ServerProcess* server_;
  static InProcessCatalog* catalog_;
};
fs::path* CatalogTest::dir_ = nullptr;
ServerProcess* CatalogTest::server_ = nullptr;
InProcessCatalog* CatalogTest::catalog_ = nullptr;

TEST_F(CatalogTest, TheServedOpenApiDocumentHoldsExactlyTheCatalogsOperations) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "yaml");
  expect_openapi_matches(*server_, catalog_->catalog(), *dir_);
}

TEST_F(CatalogTest, TheMcpToolsAreTheCatalogsMcpOperations) {
  const json tools = list_mcp_tools(*server_);
  EXPECT_EQ(tools, mcp_tools_of(catalog_->catalog()));
  std::vector<std::string> names;
  for (const json& tool : tools) names.push_back(tool["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"list_scenes", "describe_scene", "count", "size", "distance", "proximity",
                                             "room", "bev_relative_direction", "bev_route", "rank_frames",
                                             "appearance_order", "answer"}));
}

TEST_F(CatalogTest, TheToolsRouteListsTheCatalogsSymbolicTools) {
  httplib::Client client("127.0.0.1", server_->port());
  const Reply reply = to_reply(client.Get("/v1/tools"));
  ASSERT_EQ(reply.status, 200);
  const json listed = reply.body["tools"];
  EXPECT_EQ(listed, catalog_->catalog().tool_definitions());
  EXPECT_EQ(listed, wire::tool_definitions());  // the tools validate their arguments with these
  ASSERT_EQ(listed.size(), 5u);
  for (const json& definition : listed) {
    const srv::Operation* op = catalog_->catalog().mcp_tool(definition["function"]["name"]);
    ASSERT_NE(op, nullptr) << definition.dump();
    EXPECT_EQ(op->documented_path(), "/v1/scenes/{scene_id}/tools/" + definition["function"]["name"].get<std::string>());
  }
}

// The functions the model may route a question to (core's list, offered
// with routing "model") are each one catalog operation, taking arguments
// that operation's request takes, of its types, bounds and choices.
TEST_F(CatalogTest, EveryRoutingFunctionIsOneOperationsAndTakesItsArguments) {
  std::set<std::string> routed;
  for (const json& definition : wire::module_call_definitions()) {
    const json& function = definition["function"];
    const std::string name = function["name"];
    routed.insert(name);
    const auto& ops = catalog_->catalog().operations();
    const auto count = std::count_if(ops.begin(), ops.end(), [&](const srv::Operation& op) { return op.routing_function == name; });
    ASSERT_EQ(count, 1) << "routing function " << name;
    const srv::Operation& op = *std::find_if(ops.begin(), ops.end(), [&](const srv::Operation& o) { return o.routing_function == name; });
    for (const auto& [argument, schema] : function["parameters"]["properties"].items()) {
      ASSERT_TRUE(op.request_schema["properties"].contains(argument))
          << name << "." << argument << " is not an argument of " << op.name;
      const json& taken = op.request_schema["properties"][argument];
      for (const char* rule : {"type", "minimum", "maximum", "enum"}) {
        if (taken.contains(rule)) {
          EXPECT_EQ(schema.value(rule, json()), taken[rule]) << name << "." << argument << " " << rule;
        }
      }
    }
  }
  for (const srv::Operation& op : catalog_->catalog().operations()) {
    if (!op.routing_function.empty()) {
      EXPECT_EQ(routed.count(op.routing_function), 1u) << op.name;
    }
  }
}

// What the catalog says of each body holds at the real readers: where it is
// optional, an empty body is a call (200); where it is required, an empty
// body is refused (400); the admin uploads with the admin key as well.
TEST(CatalogBodies, AnEmptyBodyIsACallExactlyWhereTheCatalogSaysTheBodyIsOptional) {
  const fs::path dir = make_temp_dir("catalog-bodies");
  const fs::path config = dir / "graft.json";
  const std::string admin_key = "catalog-admin-key";
  std::ofstream(dir / "admin.keys") << admin_key << "\n";
  write_config(config, {{"server", {{"admin_keys_file", (dir / "admin.keys").string()}}},
                        {"live", {{"data_dir", (dir / "live").string()}}}});
  const auto server = start_ready_server(config, kSampleScene, dir);
  InProcessCatalog in_process(config);
  httplib::Client client("127.0.0.1", server->port());
  const httplib::Headers admin = {{"Authorization", "Bearer " + admin_key}};
  int checked = 0;
  for (const srv::Operation& op : in_process.catalog().operations()) {
    if (op.body == srv::Body::None) continue;
    std::string path = op.documented_path();
    if (const auto at = path.find("{scene_id}"); at != std::string::npos) path.replace(at, 10, "apartment");
    const httplib::Headers headers = op.access == srv::Access::Admin ? admin : httplib::Headers{};
    const Reply reply = to_reply(op.method == "PUT" ? client.Put(path, headers, "", "application/json")
                                                    : client.Post(path, headers, "", "application/json"));
    EXPECT_EQ(reply.status, op.body == srv::Body::Optional ? 200 : 400)
        << op.method << " " << path << " with an empty body: " << reply.raw.substr(0, 300);
    ++checked;
  }
  EXPECT_GE(checked, 14);  // the five tools, BEV, frames, answer, chat, MCP, the uploads
}

// The schema of `tool`'s argument `name` in an MCP tools/list reply.
json mcp_argument(const json& tools, const std::string& tool, const std::string& name) {
  const auto found = std::find_if(tools.begin(), tools.end(), [&](const json& t) { return t["name"] == tool; });
  if (found == tools.end()) return nullptr;
  return (*found)["inputSchema"]["properties"].value(name, json());
}

// The served API description states the page reader's limit, whatever the config.
void expect_frame_page_limit_stated(const ServerProcess& server) {
  httplib::Client client("127.0.0.1", server.port());
  const Reply served = to_reply(client.Get("/openapi.yaml"));
  ASSERT_EQ(served.status, 200);
  const std::string stated = "FramePageLimit: {type: integer, minimum: 1, maximum: " + std::to_string(wire::kMaxFramesPage) + ",";
  EXPECT_NE(served.raw.find(stated), std::string::npos) << "the served openapi.yaml does not state: " << stated;
}

TEST_F(CatalogTest, TheServedOpenApiDocumentStatesTheFramePageLimit) { expect_frame_page_limit_stated(*server_); }

// The limits a config sets (answer.max_k up to 1000, the BEV canvas maximum
// up to 16384) and the readers' own (rank_frames k, the ego params, the
// frame page): the MCP tools, /v1/tools, the catalog and the served API
// description say what the running server accepts, not the defaults.
TEST(CatalogLimits, TheConfigsLimitsReachTheSchemas) {
  const fs::path dir = make_temp_dir("catalog-limits");
  const fs::path config = dir / "graft.json";
  write_config(config, {{"answer", {{"max_k", 100}}}, {"bev", {{"max_width", 900}, {"max_height", 700}}}});
  const auto server = start_ready_server(config, kSampleScene, dir);
  InProcessCatalog in_process(config);
  const json tools = list_mcp_tools(*server);
  EXPECT_EQ(tools, mcp_tools_of(in_process.catalog()));
  EXPECT_EQ(mcp_argument(tools, "answer", "k")["maximum"], 100);
  for (const std::string bev_tool : {"bev_relative_direction", "bev_route"}) {
    EXPECT_EQ(mcp_argument(tools, bev_tool, "width")["maximum"], 900) << bev_tool;
    EXPECT_EQ(mcp_argument(tools, bev_tool, "height")["maximum"], 700) << bev_tool;
  }
  EXPECT_EQ(mcp_argument(tools, "rank_frames", "k")["maximum"], wire::kMaxRequestedFrames);
  for (const std::string ego_tool : {"rank_frames", "appearance_order"}) {
    const json params = mcp_argument(tools, ego_tool, "params")["properties"];
    EXPECT_EQ(params["k"]["maximum"], wire::kMaxEgoCount) << ego_tool;
    EXPECT_EQ(params["dedup_window"]["maximum"], wire::kMaxEgoCount) << ego_tool;
  }
  const auto& ops = in_process.catalog().operations();
  const auto chat = std::find_if(ops.begin(), ops.end(), [](const srv::Operation& op) { return op.name == "chat_completions"; });
  ASSERT_NE(chat, ops.end());
  EXPECT_EQ(chat->request_schema["properties"]["graft"]["properties"]["k"]["maximum"], 100);
  httplib::Client client("127.0.0.1", server->port());
  // What the schemas state is what the readers enforce: one past a stated
  // maximum is refused, naming the field; the maximum itself is drawn.
  const auto post = [&](const std::string& path, const json& body) {
    return to_reply(client.Post(path, body.dump(), "application/json"));
  };
  const auto one_past = [](const json& schema) { return schema["maximum"].get<long long>() + 1; };
  const auto with = [](json body, const json& more) {
    body.update(more);
    return body;
  };
  const std::string direction = "/v1/scenes/apartment/bev/relative-direction";
  const json view = {{"standing", "table"}, {"facing", "sofa"}, {"target", "stove"}};
  const json width = mcp_argument(tools, "bev_relative_direction", "width");
  const json height = mcp_argument(tools, "bev_relative_direction", "height");
  EXPECT_EQ(post(direction, with(view, {{"width", width["maximum"]}, {"height", height["maximum"]}})).status, 200);
  const Reply wide = post(direction, with(view, {{"width", one_past(width)}}));
  EXPECT_EQ(wide.status, 400);
  EXPECT_NE(wide.raw.find("bev.max_width"), std::string::npos) << wide.raw;
  const Reply tall = post(direction, with(view, {{"height", one_past(height)}}));
  EXPECT_EQ(tall.status, 400);
  EXPECT_NE(tall.raw.find("bev.max_height"), std::string::npos) << tall.raw;
  // The frame counts: the maximum passes the reader's range (a k above the
  // scene's frames is then refused for that, naming the frames).
  const std::string rank = "/v1/scenes/apartment/frames/rank";
  const json ego_params = mcp_argument(tools, "rank_frames", "params")["properties"];
  const json sofa = {{"classes", {"sofa"}}};
  const std::vector<std::pair<std::string, json>> counts = {{"/k", mcp_argument(tools, "rank_frames", "k")},
                                                            {"/params/k", ego_params["k"]},
                                                            {"/params/dedup_window", ego_params["dedup_window"]}};
  for (const auto& [field, schema] : counts) {
    const std::string out_of_range = field + ": must be an integer in [";
    json body = sofa;
    body[json::json_pointer(field)] = schema["maximum"];
    const Reply at_most = post(rank, body);
    EXPECT_EQ(at_most.raw.find(out_of_range), std::string::npos) << at_most.raw;
    body[json::json_pointer(field)] = one_past(schema);
    const Reply past = post(rank, body);
    EXPECT_EQ(past.status, 400) << body.dump();
    EXPECT_NE(past.raw.find(out_of_range), std::string::npos) << past.raw;
  }
  const json question = {{"scene_id", "apartment"}, {"question", "How many chairs are there?"}};
  const json answer_k = mcp_argument(tools, "answer", "k");
  EXPECT_EQ(post("/v1/answer", with(question, {{"k", answer_k["maximum"]}})).status, 200);
  const Reply many = post("/v1/answer", with(question, {{"k", one_past(answer_k)}}));
  EXPECT_EQ(many.status, 400);
  EXPECT_NE(many.raw.find("/k"), std::string::npos) << many.raw;
  const Reply listed = to_reply(client.Get("/v1/tools"));
  ASSERT_EQ(listed.status, 200);
  EXPECT_EQ(listed.body["tools"], in_process.catalog().tool_definitions());
  expect_frame_page_limit_stated(*server);
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "yaml");
  expect_openapi_matches(*server, in_process.catalog(), dir);
}

}  // namespace
}  // namespace graft::testing
