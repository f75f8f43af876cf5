// POST /v1/chat/completions and GET /v1/models through the real graft-server
// binary, keyed, with the real mock model process behind it: the official
// `openai` npm package as the client (openapi/openai_check.mjs: models, a
// rules answer, a model-backed answer, streaming, a 401), then the raw
// replies - the completion's fields, the event stream byte for byte, and what
// each bad request gets.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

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
const std::string kKey = "chat-test-key";
const std::string kCount = "How many chair(s) are in this room?";

json user_says(const std::string& text) { return json::array({{{"role", "user"}, {"content", text}}}); }

class ChatCompletionsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("chat_completions"));
    mock_ = new mock_model::MockProcess();
    std::FILE* keys = std::fopen((*dir_ / "keys.txt").c_str(), "w");
    std::fputs((kKey + "\n").c_str(), keys);
    std::fclose(keys);
    write_config(*dir_ / "graft.json",
                 {{"server", {{"api_keys_file", (*dir_ / "keys.txt").string()}}},
                  {"model", {{"base_url", mock_->base_url()}, {"model", "mock-vlm"}, {"timeout_s", 5}, {"attempt_timeout_s", 5},
                             {"retries", 0}, {"api_key_env", "GRAFT_TEST_UNSET_KEY"}}}});
    server_ = start_ready_server(*dir_ / "graft.json", kSampleScene, *dir_).release();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete mock_;
    delete dir_;
  }
  void SetUp() override {
    mock_->reset();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_read_timeout(30, 0);
  }

  httplib::Result raw_chat(const json& body, httplib::Headers headers = {}) {
    headers.emplace("Authorization", "Bearer " + kKey);
    return client_->Post("/v1/chat/completions", headers, body.dump(), "application/json");
  }
  Reply chat(const json& body, httplib::Headers headers = {}) { return to_reply(raw_chat(body, std::move(headers))); }
  Reply keyed_get(const std::string& path) {
    return to_reply(client_->Get(path.c_str(), {{"Authorization", "Bearer " + kKey}}));
  }
  // A refusal in the one error shape, naming `field` in details.field.
  void expect_refusal(const json& body, int status, const std::string& field, const std::string& words) {
    const Reply r = chat(body);
    expect_error(r, status, status == 404 ? "not_found_error" : "invalid_request_error", words);
    if (!r.body.is_object() || !r.body.contains("error")) return;  // expect_error has failed already
    const json details = r.body["error"].value("details", json::object());
    EXPECT_EQ(details.is_object() ? details.value("field", "?") : details.dump(), field) << r.raw;
  }

  static fs::path* dir_;
  static mock_model::MockProcess* mock_;
  static ServerProcess* server_;
  std::unique_ptr<httplib::Client> client_;
};
fs::path* ChatCompletionsTest::dir_ = nullptr;
mock_model::MockProcess* ChatCompletionsTest::mock_ = nullptr;
ServerProcess* ChatCompletionsTest::server_ = nullptr;

TEST_F(ChatCompletionsTest, TheOfficialOpenAiSdkListsAsksStreamsAndIsRefused) {
  GRAFT_REQUIRE_NODE_TOOLING(kOpenApiDir, "openai");
  mock_->script(json::array({{{"text", "(C) front-left."}}}));
  std::string output;
  const int status = run_node((kOpenApiDir / "openai_check.mjs").string() + " http://127.0.0.1:" +
                                  std::to_string(server_->port()) + " " + kKey,
                              output);
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("OpenAI SDK check passed"), std::string::npos) << output;
  std::printf("%s", output.c_str());
  // Only the model-backed answer reached the model, with the request's id.
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u) << sent.dump();
  EXPECT_FALSE(sent[0]["headers"].value("x-request-id", "").empty()) << sent.dump();
  EXPECT_EQ(sent[0]["image_count"], 1) << "the BEV";
}

TEST_F(ChatCompletionsTest, ModelsAreTheScenes) {
  const Reply list = keyed_get("/v1/models");
  ASSERT_EQ(list.status, 200) << list.raw;
  EXPECT_EQ(list.body["object"], "list");
  ASSERT_EQ(list.body["data"].size(), 1u) << list.raw;
  const json& model = list.body["data"][0];
  EXPECT_EQ(model["id"], "graft/apartment");
  EXPECT_EQ(model["object"], "model");
  EXPECT_EQ(model["owned_by"], "graft");
  EXPECT_TRUE(model["created"].is_number_integer());
  EXPECT_EQ(model["graft"]["scene_version"], keyed_get("/v1/scenes/apartment").body["version"]);
  // The model name as one escaped segment, as SDKs send it, and unescaped.
  for (const char* path : {"/v1/models/graft%2Fapartment", "/v1/models/graft/apartment"}) {
    const Reply one = keyed_get(path);
    ASSERT_EQ(one.status, 200) << path << ": " << one.raw;
    EXPECT_EQ(one.body, model) << path;
  }
  expect_error(keyed_get("/v1/models/graft/nope"), 404, "not_found_error", "nope");
  expect_error(get(*client_, "/v1/models"), 401, "authentication_error", "API key");
}

TEST_F(ChatCompletionsTest, TheReplyIsAChatCompletionWithTheAnswerBeside) {
  const httplib::Result result =
      raw_chat({{"model", "graft/apartment"}, {"messages", user_says(kCount)}}, {{"X-Request-Id", "chat-test-1"}});
  ASSERT_TRUE(result);
  const Reply r = to_reply(result);
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["id"], "chatcmpl-chat-test-1");
  EXPECT_EQ(r.body["object"], "chat.completion");
  EXPECT_EQ(r.body["model"], "graft/apartment");
  ASSERT_EQ(r.body["choices"].size(), 1u);
  EXPECT_EQ(r.body["choices"][0]["message"], json({{"role", "assistant"}, {"content", "5"}, {"refusal", nullptr}}));
  EXPECT_EQ(r.body["choices"][0]["finish_reason"], "stop");
  EXPECT_EQ(r.body["usage"], json({{"prompt_tokens", 0}, {"completion_tokens", 0}, {"total_tokens", 0}}));
  EXPECT_EQ(r.body["graft"]["answer"], 5);
  EXPECT_EQ(r.body["graft"]["evidence"]["call"]["name"], "count");
  EXPECT_EQ(r.body["graft"]["scene_id"], "apartment");
  EXPECT_EQ(r.body["graft"]["scene_version"], result->get_header_value("X-Graft-Scene-Version"));
  EXPECT_FALSE(r.body.contains("scene_version")) << "the version travels in the extension and the header";
  EXPECT_TRUE(mock_->chat_requests().empty()) << "a rules answer calls no model";

  // The last user message is the question; other turns and sampling members do not change it.
  const json conversation = json::array({{{"role", "system"}, {"content", "Answer briefly."}},
                                         {{"role", "user"}, {"content", "What color is the sofa?"}},
                                         {{"role", "assistant"}, {"content", "I cannot tell."}},
                                         {{"role", "user"}, {"content", json::array({{{"type", "text"}, {"text", kCount}}})}},
                                         {{"role", "assistant"}, {"content", nullptr}}});
  const Reply later = chat({{"model", "graft/apartment"}, {"messages", conversation}, {"temperature", 0.7},
                            {"max_tokens", 64}, {"n", 1}, {"user", "someone"}});
  ASSERT_EQ(later.status, 200) << later.raw;
  EXPECT_EQ(later.body["choices"][0]["message"]["content"], "5");

  // What the rules cannot answer says so, with the reason, instead of an empty reply.
  const Reply open = chat({{"model", "graft/apartment"}, {"messages", user_says("What color is the sofa?")},
                           {"graft", {{"include_evidence", false}}}});
  ASSERT_EQ(open.status, 200) << open.raw;
  EXPECT_TRUE(open.body["graft"]["needs_model"].get<bool>());
  EXPECT_FALSE(open.body["graft"].contains("evidence"));
  const std::string content = open.body["choices"][0]["message"]["content"];
  EXPECT_EQ(content.find("This needs a model"), 0u) << content;
  EXPECT_NE(content.find(open.body["graft"]["needs_model_reason"].get<std::string>()), std::string::npos) << content;
}

TEST_F(ChatCompletionsTest, AModelBackedAnswerCarriesTheModelsUsage) {
  mock_->script(json::array({{{"text", "The sofa is grey."},
                              {"usage", {{"prompt_tokens", 120}, {"completion_tokens", 5}, {"total_tokens", 125}}}}}));
  const Reply r = chat({{"model", "graft/apartment"}, {"messages", user_says("What color is the sofa?")},
                        {"graft", {{"backbone", "mllm"}, {"k", 2}}}},
                       {{"X-Request-Id", "chat-test-model"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["choices"][0]["message"]["content"], "The sofa is grey.");
  EXPECT_EQ(r.body["usage"], json({{"prompt_tokens", 120}, {"completion_tokens", 5}, {"total_tokens", 125}}));
  EXPECT_EQ(r.body["graft"]["model"]["raw_reply"], "The sofa is grey.");
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["headers"]["x-request-id"], "chat-test-model");
  EXPECT_EQ(sent[0]["image_count"], 2) << "graft.k reached the orchestrator";
  EXPECT_NE(sent[0]["body"]["messages"].dump().find("What color is the sofa?"), std::string::npos);
}

// The stream as bytes: each event one `data:` line and a blank line.
std::vector<json> events_of(const std::string& body, bool& done) {
  std::vector<json> events;
  done = false;
  size_t at = 0;
  while (at < body.size()) {
    const size_t end = body.find("\n\n", at);
    if (end == std::string::npos) break;
    const std::string event = body.substr(at, end - at);
    at = end + 2;
    EXPECT_EQ(event.rfind("data: ", 0), 0u) << event;
    if (event == "data: [DONE]") {
      done = at == body.size();
      break;
    }
    events.push_back(json::parse(event.substr(6)));
  }
  return events;
}

TEST_F(ChatCompletionsTest, StreamingSendsTheStandardChunks) {
  const httplib::Result result = raw_chat({{"model", "graft/apartment"}, {"messages", user_says(kCount)},
                                           {"stream", true}, {"stream_options", {{"include_usage", true}}}},
                                          {{"X-Request-Id", "chat-stream"}});
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  EXPECT_EQ(result->get_header_value("Content-Type"), "text/event-stream");
  EXPECT_EQ(result->get_header_value("Cache-Control"), "no-cache");
  bool done = false;
  const std::vector<json> events = events_of(result->body, done);
  EXPECT_TRUE(done) << "closed by data: [DONE]: " << result->body;
  ASSERT_EQ(events.size(), 4u) << result->body;
  for (const json& e : events) {
    EXPECT_EQ(e["id"], "chatcmpl-chat-stream");
    EXPECT_EQ(e["object"], "chat.completion.chunk");
    EXPECT_EQ(e["model"], "graft/apartment");
  }
  EXPECT_EQ(events[0]["choices"][0]["delta"]["role"], "assistant");
  EXPECT_EQ(events[1]["choices"][0]["delta"], json({{"content", "5"}}));
  EXPECT_TRUE(events[1]["choices"][0]["finish_reason"].is_null());
  EXPECT_TRUE(events[1]["usage"].is_null()) << "null until the last chunk";
  EXPECT_EQ(events[2]["choices"][0]["finish_reason"], "stop");
  EXPECT_EQ(events[2]["graft"]["answer"], 5);
  EXPECT_EQ(events[3]["choices"], json::array());
  EXPECT_EQ(events[3]["usage"]["total_tokens"], 0);

  // Without include_usage: no usage chunk, and no usage member.
  const httplib::Result plain =
      raw_chat({{"model", "graft/apartment"}, {"messages", user_says(kCount)}, {"stream", true}});
  ASSERT_TRUE(plain);
  const std::vector<json> three = events_of(plain->body, done);
  EXPECT_TRUE(done);
  ASSERT_EQ(three.size(), 3u) << plain->body;
  for (const json& e : three) EXPECT_FALSE(e.contains("usage")) << e.dump();

  // A refusal before the answer is the JSON error, not a stream.
  const Reply refused = chat({{"model", "graft/nope"}, {"messages", user_says(kCount)}, {"stream", true}});
  expect_error(refused, 404, "not_found_error", "nope");
}

TEST_F(ChatCompletionsTest, BadRequestsAreRefusedNamingTheMember) {
  const json ask = user_says(kCount);
  expect_refusal({{"model", "gpt-4o"}, {"messages", ask}}, 404, "/model", "graft/<scene_id>");
  expect_refusal({{"model", "graft/"}, {"messages", ask}}, 404, "/model", "GET /v1/models");
  expect_refusal({{"messages", ask}}, 400, "/model", "required");
  expect_refusal({{"model", "graft/apartment"}}, 400, "/messages", "required");
  expect_refusal({{"model", "graft/apartment"}, {"messages", json::array()}}, 400, "/messages", "at least one");
  expect_refusal({{"model", "graft/apartment"}, {"messages", json::array({{{"role", "system"}, {"content", "hi"}}})}},
                 400, "/messages", "role \"user\"");
  expect_refusal({{"model", "graft/apartment"}, {"messages", json::array({{{"content", "hi"}}})}}, 400,
                 "/messages/0/role", "required");
  expect_refusal({{"model", "graft/apartment"}, {"messages", user_says("  ")}}, 400, "/messages/0/content", "empty");
  const json image = json::array({{{"role", "user"},
                                   {"content", json::array({{{"type", "text"}, {"text", kCount}},
                                                            {{"type", "image_url"}, {"image_url", {{"url", "x"}}}}})}}});
  expect_refusal({{"model", "graft/apartment"}, {"messages", image}}, 400, "/messages/0/content/1/image_url",
                 "unknown field");
  const json image_only = json::array(
      {{{"role", "user"}, {"content", json::array({{{"type", "input_audio"}, {"text", "x"}}})}}});
  expect_refusal({{"model", "graft/apartment"}, {"messages", image_only}}, 400, "/messages/0/content/0/type",
                 "only text parts");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"n", 2}}, 400, "/n", "");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"tools", json::array()}}, 400, "/tools",
                 "unknown field");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"stream", "yes"}}, 400, "/stream", "");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"graft", {{"k", "many"}}}}, 400, "/graft/k", "");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"graft", {{"scene_id", "apartment"}}}}, 400,
                 "/graft/scene_id", "unknown field");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"graft", {{"backbone", "oracle"}}}}, 400,
                 "/graft/backbone", "oracle");
  expect_refusal({{"model", "graft/apartment"}, {"messages", ask}, {"stream_options", {{"include_usage", 1}}}}, 400,
                 "/stream_options/include_usage", "");
  expect_refusal({{"model", "graft/nope"}, {"messages", ask}}, 404, "?", "nope");
  // The same keys as every route.
  const Reply keyless =
      to_reply(client_->Post("/v1/chat/completions", json{{"model", "graft/apartment"}, {"messages", ask}}.dump(),
                             "application/json"));
  expect_error(keyless, 401, "authentication_error", "API key");
}

}  // namespace
}  // namespace graft::testing
