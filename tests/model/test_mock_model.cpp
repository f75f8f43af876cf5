// The mock model server itself: it must be as strict as a real
// OpenAI-compatible server, or client tests against it prove little.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "mock_suite.h"

using nlohmann::json;

namespace {

class MockModelTest : public mock_model::MockSuite<MockModelTest> {
 public:
  static std::vector<std::string> mock_args() { return {"--model", "served-vlm"}; }

 protected:
  httplib::Result post_chat(const json& body) {
    httplib::Client client("127.0.0.1", mock_->port());
    return client.Post("/v1/chat/completions", body.dump(), "application/json");
  }

};

const json kUser = {{"role", "user"}, {"content", "hi"}};
const json kAskCount = {
    {"role", "assistant"},
    {"content", nullptr},
    {"tool_calls",
     {{{"id", "c1"}, {"type", "function"}, {"function", {{"name", "count"}, {"arguments", "{}"}}}}}}};
const json kCountResult = {{"role", "tool"}, {"tool_call_id", "c1"}, {"content", "4"}};

TEST_F(MockModelTest, ListsItsModel) {
  httplib::Client client("127.0.0.1", mock_->port());
  const auto res = client.Get("/v1/models");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(json::parse(res->body)["data"][0]["id"], "served-vlm");
}

TEST_F(MockModelTest, DefaultReplyWhenTheScriptIsEmpty) {
  const auto res = post_chat({{"model", "m"}, {"messages", {kUser}}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  const json body = json::parse(res->body);
  EXPECT_EQ(body["object"], "chat.completion");
  EXPECT_EQ(body["choices"][0]["message"]["content"], "mock reply");

  mock_->set_default({{"text", "always this"}});
  EXPECT_EQ(json::parse(post_chat({{"model", "m"}, {"messages", {kUser}}})->body)["choices"][0]["message"]
                                                                               ["content"],
            "always this");
}

TEST_F(MockModelTest, RejectsRequestsARealServerWouldReject) {
  const std::vector<std::pair<json, std::string>> cases = {
      {{{"messages", {kUser}}}, "model is required"},
      {{{"model", "m"}, {"messages", json::array()}}, "messages must be a non-empty array"},
      {{{"model", "m"}, {"messages", {{{"role", "robot"}, {"content", "x"}}}}}, "messages[0].role"},
      {{{"model", "m"}, {"messages", {kUser, {{"role", "tool"}, {"content", "4"}}}}},
       "messages[1].tool_call_id is required"},
      {{{"model", "m"},
        {"messages",
         {{{"role", "assistant"},
           {"content", nullptr},
           {"tool_calls", {{{"id", "c1"}, {"type", "function"}, {"function", {{"name", "count"}, {"arguments", json::object()}}}}}}}}}},
       "function.arguments must be a JSON string"},
      {{{"model", "m"},
        {"messages",
         {{{"role", "user"},
           {"content", {{{"type", "image_url"}, {"image_url", {{"url", "data:image/gif;base64,R0lG"}}}}}}}}}},
       "messages[0].content[0].image_url.url"},
      {{{"model", "m"}, {"messages", {kUser}}, {"tool_choice", {{"type", "function"}, {"function", {{"name", "bev"}}}}}},
       "not in tools"},
      {{{"model", "m"}, {"messages", {kUser}}, {"stream", true}}, "stream"},
      // Tool results must directly follow the assistant turn that asked for them.
      {{{"model", "m"}, {"messages", {kUser, {{"role", "tool"}, {"tool_call_id", "c9"}, {"content", "4"}}}}},
       "messages[1] with role 'tool' must answer a tool_call id"},
      {{{"model", "m"}, {"messages", {kAskCount, kUser, kCountResult}}},
       "messages[0] has tool_calls without following tool messages for: c1"},
      {{{"model", "m"}, {"messages", {kUser, kAskCount}}}, "without following tool messages"},
  };
  mock_->script(json::array({{{"text", "kept for later"}}}));
  for (const auto& [body, problem] : cases) {
    const auto res = post_chat(body);
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 400) << body.dump();
    const std::string message = json::parse(res->body)["error"]["message"];
    EXPECT_NE(message.find(problem), std::string::npos) << message;
  }
  EXPECT_EQ(mock_->pending_script(), 1u);  // rejected requests consume nothing
  EXPECT_EQ(mock_->chat_requests().size(), cases.size());
  EXPECT_EQ(mock_->chat_requests()[0]["outcome"], "rejected 400");
}

TEST_F(MockModelTest, AcceptsAToolTurnInOrder) {
  const auto res = post_chat({{"model", "m"}, {"messages", {kUser, kAskCount, kCountResult}}});
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200) << res->body;
}

TEST_F(MockModelTest, RejectsBadScriptsNamingTheItem) {
  const std::vector<std::pair<json, std::string>> cases = {
      {json::array({{{"text", "ok"}}, {{"fault", "explode"}}}), "script[1].fault 'explode'"},
      {json::array({{{"fault", "status"}, {"status", 200}}}), "script[0].status"},
      {json::array({{{"fault", "delay"}}}), "script[0].ms"},
      {json::array({{{"tool_call", {{"arguments", json::object()}}}}}), "script[0].tool_call.name"},
      {json::array({json::object()}), "needs text, tool_call or fault"},
  };
  for (const auto& [script, problem] : cases) {
    try {
      mock_->script(script);
      ADD_FAILURE() << "accepted " << script.dump();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(mock_->pending_script(), 0u);  // a bad script queues nothing
}

// Held replies answer in arrival order, one per released count, and a
// release given before a hold arrives lets it through at once.
TEST_F(MockModelTest, HeldRepliesWaitForTheirRelease) {
  mock_->script(json::array({{{"fault", "hold"}, {"text", "first"}}, {{"fault", "hold"}, {"text", "second"}},
                             {{"fault", "hold"}, {"text", "third"}}}));
  std::string first, second;
  const auto reply_text = [&](std::string& into) {
    const auto res = post_chat({{"model", "m"}, {"messages", {kUser}}});
    into = res && res->status == 200 ? json::parse(res->body)["choices"][0]["message"]["content"].get<std::string>()
                                     : "no reply";
  };
  const auto wait_held = [&](int count) {
    for (int i = 0; i < 3000 && mock_->held() != count; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return mock_->held() == count;
  };
  std::thread a([&] { reply_text(first); });
  ASSERT_TRUE(wait_held(1));
  std::thread b([&] { reply_text(second); });
  ASSERT_TRUE(wait_held(2));
  EXPECT_TRUE(first.empty() && second.empty()) << "nothing answers before a release";
  mock_->release(1);
  a.join();
  EXPECT_EQ(first, "first");
  EXPECT_EQ(mock_->held(), 1) << "one release lets one hold answer";
  mock_->release(2);  // the waiting one, and the next to arrive
  b.join();
  EXPECT_EQ(second, "second");
  std::string third;
  reply_text(third);
  EXPECT_EQ(third, "third");
  EXPECT_EQ(mock_->held(), 0);
}

TEST_F(MockModelTest, ResetEndsEveryHoldWithoutAReply) {
  mock_->set_default({{"fault", "hold"}, {"text", "never"}});
  bool answered = true;
  std::thread caller([&] { answered = static_cast<bool>(post_chat({{"model", "m"}, {"messages", {kUser}}})); });
  for (int i = 0; i < 3000 && mock_->held() != 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_EQ(mock_->held(), 1);
  mock_->reset();
  caller.join();
  EXPECT_FALSE(answered) << "a hold ended by a reset drops its connection";
  EXPECT_EQ(mock_->held(), 0);
}

TEST_F(MockModelTest, ResetForgetsEverything) {
  mock_->script(json::array({{{"text", "a"}}, {{"text", "b"}}}));
  post_chat({{"model", "m"}, {"messages", {kUser}}});
  EXPECT_EQ(mock_->chat_requests().size(), 1u);
  mock_->reset();
  EXPECT_EQ(mock_->chat_requests().size(), 0u);
  EXPECT_EQ(mock_->pending_script(), 0u);
}

}  // namespace
