// The model.* dialect settings through the real graft-server binary and a
// real mock model server: max_tokens on every call in the dialect's field,
// tool_choice only with the routing tools, routing by a JSON-in-text prompt
// for servers without tool calling (set, or learnt from their refusal), a
// reply cut off at max_tokens, Ollama's context size, and the optional
// readiness check of the model server.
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

TEST(ModelDialect, WithToolCallsOffModelRoutingAsksForTheCallInTheText) {
  mock_model::MockProcess mock({"--model", "vlm"});
  Served s("dialect_no_tools", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"tool_calls", false}});
  ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
  mock.script(json::array({{{"text", R"(The call: {"name": "count", "arguments": {"class": "chair"}})"}}, {{"text", "5"}}}));
  const Reply r = s.answer({{"question", "How many chair(s) are in this room?"}, {"routing", "model"}, {"backbone", "mllm"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["module"], "tools");
  EXPECT_EQ(r.body["answer"], 5);
  EXPECT_EQ(r.body["evidence"]["call"]["name"], "count");
  const json sent = mock.chat_requests();
  ASSERT_EQ(sent.size(), 2u);
  for (const json& request : sent) {
    EXPECT_FALSE(request["body"].contains("tools"));
    EXPECT_FALSE(request["body"].contains("tool_choice"));
    for (const json& message : request["body"]["messages"]) {
      EXPECT_NE(message["role"], "tool") << request["body"].dump();
      EXPECT_FALSE(message.contains("tool_calls")) << request["body"].dump();
    }
  }
  EXPECT_NE(sent[0]["body"]["messages"][0]["content"].get<std::string>().find("- count: "), std::string::npos);
}

TEST(ModelDialect, AServerThatRefusesToolsIsAskedAgainWithThePrompt) {
  mock_model::MockProcess mock({"--model", "vlm"});
  Served s("dialect_refused_tools", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"dialect", "llama.cpp"}});
  ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
  // llama.cpp's server started without --jinja.
  mock.script(json::array({{{"fault", "status"}, {"status", 500}, {"message", "tools param requires --jinja flag"}},
                           {{"text", R"({"name": "count", "arguments": {"class": "chair"}})"}},
                           {{"text", "5"}}}));
  const Reply r =
      s.answer({{"question", "How many chair(s) are in this room?"}, {"routing", "model"}, {"backbone", "mllm"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["evidence"]["call"]["name"], "count");
  EXPECT_EQ(mock.chat_requests().size(), 3u);  // refused, routed by the prompt, answered
  EXPECT_NE(s.server->log().find("refused tools"), std::string::npos) << s.server->log();
}

TEST(ModelDialect, AReplyCutOffAtMaxTokensIsA502NamingTheSetting) {
  mock_model::MockProcess mock({"--model", "vlm"});
  Served s("dialect_cut_off", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"dialect", "vllm"}, {"max_tokens", 40}});
  ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
  // A thinking model without a reasoning parser, still thinking at the limit.
  mock.script(json::array({{{"text", "Okay, the sofa is at x = 2.1 and the tv"}, {"finish_reason", "length"}}}));
  const Reply cut = s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  // No </think> came: the text is an answer to this dialect, cut short but there.
  EXPECT_EQ(cut.status, 200) << cut.raw;
  mock.script(json::array({{{"text", "<think>Okay, the sofa is at x = 2.1 and the tv"}, {"finish_reason", "length"}}}));
  const Reply r = s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  EXPECT_EQ(r.status, 502) << r.raw;
  EXPECT_EQ(r.body["error"]["type"], "upstream_error");
  EXPECT_NE(r.raw.find("raise model.max_tokens (now 40)"), std::string::npos) << r.raw;
}

TEST(ModelDialect, EachDialectSendsItsOwnFields) {
  mock_model::MockProcess mock({"--model", "vlm"});
  {
    Served s("dialect_reasoning", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"dialect", "openai-reasoning"},
                                   {"max_tokens", 4000}});
    ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
    mock.script(json::array({{{"text", "beige"}}}));
    ASSERT_EQ(s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}}).status, 200);
    const json body = mock.chat_requests()[0]["body"];
    EXPECT_EQ(body["max_completion_tokens"], 4000);
    EXPECT_FALSE(body.contains("max_tokens"));
    EXPECT_FALSE(body.contains("temperature"));
  }
  mock.reset();
  {
    Served s("dialect_ollama", {{"base_url", mock.base_url()}, {"model", "vlm"}, {"dialect", "ollama"},
                                {"context_tokens", 32768}});
    ASSERT_TRUE(wait_until_ready(*s.client)) << s.server->log();
    mock.script(json::array({{{"text", "beige"}}}));
    const Reply r = s.answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
    ASSERT_EQ(r.status, 200) << r.raw;
    EXPECT_EQ(r.body["answer_text"], "beige");
    const json sent = mock.chat_requests()[0];
    EXPECT_EQ(sent["path"], "/api/chat");
    EXPECT_EQ(sent["body"]["options"]["num_ctx"], 32768);
    EXPECT_EQ(sent["body"]["options"]["num_predict"], 512);
  }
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
