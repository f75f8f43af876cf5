// The model.* dialect settings through the real graft-server binary and a
// real mock model server: max_tokens on every call, tool_choice only with the
// routing tools, tools turned off for servers without tool calling, and the
// optional readiness check of the model server.
#include <gtest/gtest.h>

#include "closed_port.h"
#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

// /ready once the scenes have loaded: 200, or the 503 that names the model server.
Reply ready_once_loaded(httplib::Client& client) {
  Reply r;
  for (int i = 0; i < 1500; ++i) {
    r = get(client, "/ready");
    if (r.status == 200 || r.raw.find("model server") != std::string::npos) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return r;
}

struct Served {
  Served(const std::string& name, const json& model_settings)
      : dir(make_temp_dir(name)) {
    write_config(dir / "graft.json", {{"model", model_settings}});
    server = std::make_unique<ServerProcess>(
        std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
                                 kSampleScene, "--port", "0"},
        dir / "server.log");
    client = std::make_unique<httplib::Client>("127.0.0.1", server->port());
    client->set_read_timeout(30, 0);
  }
  Reply answer(json body) {
    body["scene_id"] = "apartment";
    return post(*client, "/v1/answer", body.dump());
  }
  fs::path dir;
  std::unique_ptr<ServerProcess> server;
  std::unique_ptr<httplib::Client> client;
};

TEST(ModelDialect, MaxTokensOnEveryCallAndToolChoiceOnlyWithTheRoutingTools) {
  mock_model::MockProcess mock({"--model", "vlm"});
  Served s("dialect_tokens", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"max_tokens", 77}});
  ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();

  mock.script(json::array({{{"text", "beige"}}}));
  ASSERT_EQ(s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}}).status, 200);
  json sent = mock.chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["body"]["max_tokens"], 77);
  EXPECT_FALSE(sent[0]["body"].contains("tools"));
  EXPECT_FALSE(sent[0]["body"].contains("tool_choice"));

  mock.reset();
  mock.script(json::array({{{"tool_call", {{"name", "count"}, {"arguments", {{"class", "chair"}}}}}},
                           {{"text", "5"}}}));
  const Reply routed = s.answer({{"question", "How many chair(s) are in this room?"}, {"routing", "model"}});
  ASSERT_EQ(routed.status, 200) << routed.raw;
  sent = mock.chat_requests();
  ASSERT_GE(sent.size(), 1u);
  EXPECT_EQ(sent[0]["body"]["tool_choice"], "auto");
  EXPECT_TRUE(sent[0]["body"]["tools"].is_array());
  EXPECT_EQ(sent[0]["body"]["max_tokens"], 77);
}

TEST(ModelDialect, WithToolCallsOffModelRoutingIsA400AndTheModelIsNotCalled) {
  mock_model::MockProcess mock({"--model", "vlm"});
  Served s("dialect_no_tools", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"tool_calls", false}});
  ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
  const Reply r = s.answer({{"question", "How many chair(s) are in this room?"}, {"routing", "model"}});
  EXPECT_EQ(r.status, 400) << r.raw;
  EXPECT_EQ(r.body["error"]["type"], "invalid_request_error");
  EXPECT_NE(r.raw.find("model.tool_calls"), std::string::npos) << r.raw;
  EXPECT_EQ(mock.chat_requests().size(), 0u);
  // Plain model answers still work.
  mock.script(json::array({{{"text", "beige"}}}));
  EXPECT_EQ(s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}}).status, 200);
}

TEST(ModelDialect, ReadinessWaitsForTheModelServerToServeTheConfiguredModel) {
  mock_model::MockProcess mock({"--model", "vlm"});
  {
    Served s("dialect_ready", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"check_ready", true}});
    ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
    const Reply r = get(*s.client, "/ready");
    EXPECT_EQ(r.status, 200) << r.raw;
    EXPECT_EQ(r.body["model"], "vlm");
  }
  {  // The server is up but serves another model (vLLM's --served-model-name): not ready.
    Served s("dialect_wrong_model", {{"base_url", mock.base_url()}, {"model", "other"}, {"check_ready", true}});
    const Reply r = ready_once_loaded(*s.client);
    EXPECT_EQ(r.status, 503) << r.raw;
    EXPECT_EQ(r.body["error"]["type"], "unavailable_error");
    EXPECT_NE(r.raw.find("'other' (it lists: vlm)"), std::string::npos) << r.raw;
    EXPECT_EQ(get(*s.client, "/health").status, 200);  // alive, just not ready
  }
  {  // Nothing listens: not ready, naming the endpoint.
    const ClosedPort refused;
    const std::string base_url = "http://127.0.0.1:" + std::to_string(refused.port()) + "/v1";
    Served s("dialect_no_model", {{"base_url", base_url}, {"model", "vlm"}, {"check_ready", true}});
    const Reply r = ready_once_loaded(*s.client);
    EXPECT_EQ(r.status, 503) << r.raw;
    EXPECT_NE(r.raw.find(base_url + "/models"), std::string::npos) << r.raw;
  }
}

}  // namespace
}  // namespace graft::testing
