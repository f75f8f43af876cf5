// POST /v1/answer through the real graft-server binary, with a real mock model
// server process behind it: both backbones, both routings, every model fault,
// and what each bad request gets.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdlib>
#include <memory>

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
const std::string kDirection =
    "If I am standing by the sofa and facing the tv, is the stove to my front-left, front-right, "
    "back-left, or back-right?";
const json kDirectionOptions = {"A. back-right", "B. front-right", "C. front-left", "D. back-left"};

class AnswerRoutesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir("answer_routes"));
    mock_ = new mock_model::MockProcess();
    write_config(*dir_ / "graft.json",
                 {{"model", {{"base_url", mock_->base_url()}, {"model", "mock-vlm"}, {"timeout_s", 1.5}, {"attempt_timeout_s", 1.5},
                             {"retries", 1}, {"api_key_env", "GRAFT_TEST_UNSET_KEY"}}}});
    server_ = new ServerProcess({GRAFT_SERVER_BINARY, "--config", (*dir_ / "graft.json").string(),
                                 "--scenes", kSampleScene, "--port", "0"},
                                *dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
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

  Reply answer(json body) {
    if (!body.contains("scene_id")) body["scene_id"] = "apartment";
    return post(*client_, "/v1/answer", body.dump());
  }
  void expect_error(const Reply& r, int status, const std::string& type, const std::string& words) {
    EXPECT_EQ(r.status, status) << r.raw;
    EXPECT_EQ(r.body["error"]["code"], status) << r.raw;
    EXPECT_EQ(r.body["error"]["type"], type) << r.raw;
    EXPECT_NE(r.body["error"]["message"].get<std::string>().find(words), std::string::npos) << r.raw;
  }

  static fs::path* dir_;
  static mock_model::MockProcess* mock_;
  static ServerProcess* server_;
  std::unique_ptr<httplib::Client> client_;
};

fs::path* AnswerRoutesTest::dir_ = nullptr;
mock_model::MockProcess* AnswerRoutesTest::mock_ = nullptr;
ServerProcess* AnswerRoutesTest::server_ = nullptr;

TEST_F(AnswerRoutesTest, RulesBackboneAnswersWithoutTheModel) {
  const Reply r = answer({{"question", "How many chair(s) are in this room?"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["answer"], 5);
  EXPECT_EQ(r.body["family"], "object_counting");
  EXPECT_EQ(r.body["module"], "tools");
  EXPECT_EQ(r.body["backbone"], "rules");
  EXPECT_EQ(r.body["needs_model"], false);
  EXPECT_EQ(r.body["evidence"]["call"]["name"], "count");
  for (const char* t : {"parse", "evidence", "model", "total"}) EXPECT_TRUE(r.body["timings_ms"].contains(t));
  EXPECT_TRUE(mock_->chat_requests().empty());

  const Reply lean = answer({{"question", "How many chair(s) are in this room?"}, {"include_evidence", false}});
  EXPECT_FALSE(lean.body.contains("evidence"));
}

TEST_F(AnswerRoutesTest, RulesBackboneSaysWhenItNeedsTheModel) {
  const Reply r = answer({{"question", "What color is the sofa?"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_TRUE(r.body["needs_model"].get<bool>());
  EXPECT_TRUE(r.body["answer"].is_null());
  EXPECT_EQ(r.body["module"], "ego");
  EXPECT_EQ(r.body["evidence"]["images"], 2);
  EXPECT_NE(r.body["needs_model_reason"].get<std::string>().find("model"), std::string::npos);
  // An answered question carries no reason.
  EXPECT_FALSE(answer({{"question", "How many chair(s) are in this room?"}}).body.contains("needs_model_reason"));
}

TEST_F(AnswerRoutesTest, MllmBackboneSendsTheBevAndNormalisesTheReply) {
  mock_->script(json::array({{{"text", "Looking at the arrow: (C) front-left."}}}));
  const Reply r = answer({{"question", kDirection}, {"options", kDirectionOptions}, {"backbone", "mllm"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["answer"], "C");
  EXPECT_EQ(r.body["module"], "bev");
  EXPECT_EQ(r.body["model"]["raw_reply"], "Looking at the arrow: (C) front-left.");
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["image_count"], 1);
  EXPECT_EQ(sent[0]["body"]["model"], "mock-vlm");
  EXPECT_FALSE(sent[0]["headers"].contains("authorization"));  // the key variable is unset
  const std::string prompt = sent[0]["body"]["messages"].back()["content"].dump();
  EXPECT_NE(prompt.find("dashed dark-blue arrow"), std::string::npos);
  EXPECT_NE(prompt.find("data:image/png;base64,"), std::string::npos);
}

TEST_F(AnswerRoutesTest, BevEvidenceCarriesEachLabelsLayout) {
  const Reply r = answer({{"question", kDirection}, {"options", kDirectionOptions}});
  ASSERT_EQ(r.status, 200) << r.raw;
  const json& key = r.body["evidence"]["result"]["key"];
  ASSERT_EQ(key.size(), 3u) << "the three roles";
  for (size_t i = 0; i < key.size(); ++i) {
    const auto box = key[i]["label_box"].get<std::vector<int>>();
    ASSERT_EQ(box.size(), 4u) << key[i].dump();
    EXPECT_EQ(key[i]["footprint_box"].size(), 4u) << key[i].dump();
    EXPECT_FALSE(key[i]["covers_footprint"].get<bool>()) << key[i].dump();
    for (size_t j = 0; j < i; ++j) {
      const auto other = key[j]["label_box"].get<std::vector<int>>();
      EXPECT_FALSE(box[0] < other[2] && other[0] < box[2] && box[1] < other[3] && other[1] < box[3]);
    }
  }
}

TEST_F(AnswerRoutesTest, ModelRoutingRunsTheCallTheModelChooses) {
  mock_->script(json::array(
      {{{"tool_call", {{"name", "distance"}, {"arguments", {{"class_a", "sofa"}, {"class_b", "tv"}}},
                       {"arguments_as", "string"}}}},
       {{"text", "The distance is 4.2 m."}}}));
  const Reply r = answer({{"question", "Measuring from the closest point of each object, what is the "
                                       "distance between the sofa and the tv (in meters)?"},
                          {"backbone", "mllm"},
                          {"routing", "model"}});
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_DOUBLE_EQ(r.body["answer"].get<double>(), 4.2);
  EXPECT_EQ(r.body["model"]["routing_call"]["name"], "distance");
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_TRUE(sent[0]["body"].contains("tools"));
  const json& second = sent[1]["body"]["messages"];
  bool has_tool_turn = false;
  for (const auto& m : second) has_tool_turn = has_tool_turn || m["role"] == "tool";
  EXPECT_TRUE(has_tool_turn);
}

TEST_F(AnswerRoutesTest, ModelFaultsBecome502And504AndTheServerKeepsServing) {
  mock_->script(json::array({{{"fault", "status"}, {"status", 500}}, {{"fault", "status"}, {"status", 500}}}));
  Reply r = answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  expect_error(r, 502, "upstream_error", "127.0.0.1");

  mock_->script(json::array({{{"fault", "delay"}, {"ms", 5000}, {"text", "late"}}}));
  r = answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  expect_error(r, 504, "upstream_timeout", "");

  mock_->script(json::array({{{"fault", "malformed"}}}));
  r = answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
  expect_error(r, 502, "upstream_error", "malformed");

  // Headers past the limit name it, whether libcurl's cap on one header or
  // ours on all of them is hit first (not "Out of memory").
  for (const int bytes : {200 * 1024, 80 * 1024}) {
    mock_->reset();
    mock_->script(json::array({{{"fault", "headers"}, {"bytes", bytes}}, {{"fault", "headers"}, {"bytes", bytes}}}));
    r = answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}});
    expect_error(r, 502, "upstream_error", "reply headers over the limit of 65536 bytes");
  }
  mock_->reset();

  mock_->script(json::array({{{"text", "I will not pick a tool"}}}));
  r = answer({{"question", "What color is the sofa?"}, {"backbone", "mllm"}, {"routing", "model"}});
  expect_error(r, 502, "upstream_error", "chose no module");

  // Loaded data and workers survive every fault.
  r = answer({{"question", "How many chair(s) are in this room?"}});
  EXPECT_EQ(r.body["answer"], 5);
}

TEST_F(AnswerRoutesTest, BadRequestsGetTheOneErrorShape) {
  expect_error(answer(json::object()), 400, "invalid_request_error", "/question: is required");
  expect_error(answer({{"question", 7}}), 400, "invalid_request_error", "/question: must be a non-empty string");
  expect_error(post(*client_, "/v1/answer", std::string(R"({"question": "How many chairs?"})")), 400,
               "invalid_request_error", "/scene_id: is required");
  expect_error(answer({{"scene_id", "nowhere"}, {"question", "How many chairs?"}}), 404, "not_found_error",
               "nowhere");
  expect_error(answer({{"question", "How many chairs?"}, {"backbone", "oracle"}}), 400,
               "invalid_request_error", "'backbone'");
  expect_error(answer({{"question", "How many chairs?"}, {"routing", "dice"}}), 400,
               "invalid_request_error", "'routing'");
  expect_error(answer({{"question", "How many chairs?"}, {"options", "A"}}), 400, "invalid_request_error",
               "/options: must be an array, got string");
  expect_error(answer({{"question", "How many chairs?"}, {"options", {1}}}), 400, "invalid_request_error",
               "/options/0: must be a non-empty string");
  expect_error(answer({{"question", "How many chairs?"}, {"k", "two"}}), 400, "invalid_request_error", "/k: must be an integer");
  expect_error(answer({{"question", "How many chairs?"}, {"colour", "blue"}}), 400, "invalid_request_error",
               "/colour: unknown field");
  expect_error(answer({{"question", "Sing me a song about the sea"}}), 422, "unprocessable_error", "");
  expect_error(post(*client_, "/v1/answer", std::string("{not json")), 400, "invalid_request_error", "");
}

TEST(AnswerRoutesUnreachableModel, ModelDownIs502NamingTheEndpoint) {
  const fs::path dir = make_temp_dir("answer_unreachable");
  const ClosedPort refused;  // bound, never listening: connections are refused
  const std::string base_url = "http://127.0.0.1:" + std::to_string(refused.port()) + "/v1";
  // A refused connection is retried until the call's deadline, whatever model.retries says.
  write_config(dir / "graft.json",
               {{"model", {{"base_url", base_url}, {"retries", 0}, {"timeout_s", 1}, {"attempt_timeout_s", 1}}}});
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
                        kSampleScene, "--port", "0"},
                       dir / "server.log");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  const json body = {{"scene_id", "apartment"}, {"question", "What color is the sofa?"}, {"backbone", "mllm"}};
  const Reply r = post(client, "/v1/answer", body.dump());
  EXPECT_EQ(r.status, 502) << r.raw;
  EXPECT_EQ(r.body["error"]["type"], "upstream_error");
  EXPECT_NE(r.body["error"]["message"].get<std::string>().find(base_url), std::string::npos) << r.raw;
  EXPECT_NE(r.raw.find("connection refused"), std::string::npos) << r.raw;
  EXPECT_GT(r.body["error"]["details"]["attempts"].get<int>(), 1) << r.raw;
}

// The key named by model.api_key_env reaches the model as a bearer token: the
// mock refuses every request without exactly this key (HTTP 401, a 502 here).
TEST(AnswerRoutesApiKey, TheNamedVariablesKeyIsForwardedToTheModel) {
  const std::string key = "sk-graft-forwarded-4711";
  mock_model::MockProcess guarded({"--require-api-key", key});
  setenv("GRAFT_TEST_FORWARDED_KEY", key.c_str(), 1);  // the server inherits it
  const fs::path dir = make_temp_dir("answer_api_key");
  write_config(dir / "graft.json", {{"model", {{"base_url", guarded.base_url()},
                                               {"api_key_env", "GRAFT_TEST_FORWARDED_KEY"},
                                               {"retries", 0}}}});
  ServerProcess server({GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
                        kSampleScene, "--port", "0"},
                       dir / "server.log");
  unsetenv("GRAFT_TEST_FORWARDED_KEY");
  httplib::Client client("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(client)) << server.log();
  guarded.script(json::array({{{"text", "C"}}}));
  const json body = {{"scene_id", "apartment"}, {"question", kDirection}, {"options", kDirectionOptions},
                     {"backbone", "mllm"}};
  const Reply r = post(client, "/v1/answer", body.dump());
  ASSERT_EQ(r.status, 200) << r.raw;
  EXPECT_EQ(r.body["answer"], "C");
  const json sent = guarded.chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["headers"]["authorization"], "Bearer " + key);
  EXPECT_EQ(sent[0]["outcome"], "text");
  server.stop(SIGTERM, 20);
  EXPECT_EQ(server.log().find(key), std::string::npos) << "the key reached the log";
}

}  // namespace
}  // namespace graft::testing
