// How real model servers differ, against the real mock-model-server process:
// OpenAI's retry-after-ms, a Retry-After longer than our own backoff cap,
// attempts shorter than the call so a timeout leaves room for the retry,
// upstream 4xx messages and types kept, reasoning models' <think> blocks, and
// the model list a readiness check reads.
#include <gtest/gtest.h>
#include <httplib.h>

#include <thread>

#include "common/error.h"
#include "mllm/chat_client.h"
#include "mock_suite.h"
#include "mllm/wire_format.h"

using graft::Error;
using graft::ErrorKind;
using graft::mllm::ChatClient;
using graft::mllm::ChatRequest;
using graft::mllm::ClientConfig;
using graft::mllm::ContentPart;
using nlohmann::json;

namespace {

class DialectTest : public mock_model::MockSuite<DialectTest> {
 public:
  static std::vector<std::string> mock_args() { return {"--model", "served-vlm"}; }

 protected:
  static ClientConfig config() {
    ClientConfig c;
    c.base_url = mock_->base_url();
    c.model = "served-vlm";
    c.connect_timeout_ms = 1000;
    c.request_timeout_ms = 5000;
    c.deadline_ms = 8000;
    c.max_retries = 2;
    c.backoff_base_ms = 1;
    c.backoff_max_ms = 20;  // our own backoff is tiny: any longer wait came from the server
    return c;
  }
  static ChatRequest question() {
    ChatRequest request;
    request.user = {ContentPart::text("Which?")};
    return request;
  }
  static Error error_of(const ClientConfig& c) {
    try {
      ChatClient(c).complete(question());
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "expected an error";
    return Error(ErrorKind::Internal, "none");
  }

};

TEST_F(DialectTest, RetryAfterLongerThanTheBackoffCapIsWaitedInFull) {
  mock_->script(json::array({{{"fault", "status"}, {"status", 429}, {"retry_after", 1}}, {{"text", "A"}}}));
  const auto reply = ChatClient(config()).complete(question());
  EXPECT_EQ(reply.text, "A");
  EXPECT_EQ(reply.backoff_ms, std::vector<long>{1000});  // not the 20 ms cap
}

TEST_F(DialectTest, RetryAfterMsIsReadAndWinsOverRetryAfter) {
  // OpenAI sends both; the millisecond one is the precise wait.
  mock_->script(json::array({{{"fault", "status"}, {"status", 429}, {"retry_after", 3600}, {"retry_after_ms", "250.7"}},
                             {{"text", "B"}}}));
  const auto reply = ChatClient(config()).complete(question());
  EXPECT_EQ(reply.text, "B");
  EXPECT_EQ(reply.backoff_ms, std::vector<long>{250});
  // Garbage in retry-after-ms is as if absent: Retry-After decides.
  mock_->script(json::array({{{"fault", "status"}, {"status", 503}, {"retry_after", 0}, {"retry_after_ms", "soon"}},
                             {{"text", "C"}}}));
  EXPECT_EQ(ChatClient(config()).complete(question()).backoff_ms, std::vector<long>{0});
}

TEST_F(DialectTest, ARetryAfterBeyondTheDeadlineEndsTheCallAtOnceAndIsReported) {
  mock_->set_default({{"fault", "status"}, {"status", 429}, {"retry_after", 3600}, {"message", "quota"}});
  const Error e = error_of(config());
  EXPECT_EQ(e.status(), 502);
  EXPECT_EQ(e.details()["attempts"], 1);
  EXPECT_EQ(e.details()["retry_after_ms"], 3600000);
  EXPECT_EQ(e.details()["upstream_type"], "rate_limit_error");
  EXPECT_EQ(mock_->chat_requests().size(), 1u);
}

TEST_F(DialectTest, AnAttemptThatTimesOutLeavesRoomForTheRetry) {
  ClientConfig c = config();
  c.request_timeout_ms = 400;  // per attempt, of a 8 s call
  mock_->script(json::array({{{"fault", "delay"}, {"ms", 3000}, {"text", "late"}}, {{"text", "D"}}}));
  const auto reply = ChatClient(c).complete(question());
  EXPECT_EQ(reply.text, "D");
  EXPECT_EQ(reply.attempts, 2);
}

TEST_F(DialectTest, UpstreamClientErrorsKeepTheirMessageAndTypeAndAreNotRetried) {
  mock_->set_default({{"fault", "status"}, {"status", 400}, {"message", "At most 8 image(s) may be provided in one request."}});
  const Error e = error_of(config());
  EXPECT_EQ(e.status(), 502);
  EXPECT_EQ(e.details()["upstream_status"], 400);
  EXPECT_EQ(e.details()["upstream_message"], "At most 8 image(s) may be provided in one request.");
  EXPECT_EQ(e.details()["upstream_type"], "invalid_request_error");
  EXPECT_NE(std::string(e.what()).find("At most 8 image(s)"), std::string::npos) << e.what();
  EXPECT_EQ(mock_->chat_requests().size(), 1u);
  // vLLM's older top-level shape: the type is read from there.
  mock_->set_default({{"fault", "status"}, {"status", 400}, {"error_shape", "vllm"}, {"message", "bad model"}});
  const Error v = error_of(config());
  EXPECT_EQ(v.details()["upstream_message"], "bad model");
  EXPECT_EQ(v.details()["upstream_type"], "BadRequestError");
}

TEST_F(DialectTest, ThinkBlocksAreNotPartOfTheAnswer) {
  mock_->script(json::array({{{"text", "<think>The sofa is left of the tv, so...</think>\n\nC. front-left"}}}));
  EXPECT_EQ(ChatClient(config()).complete(question()).text, "C. front-left");
  // Cut off while thinking: no answer at all rather than half a thought.
  mock_->script(json::array({{{"text", "<think>First, the stove is"}}}));
  EXPECT_EQ(ChatClient(config()).complete(question()).text, "");
}

TEST(ThinkBlocks, EveryBlockGoesAndTheRestIsKeptInOrder) {
  using graft::mllm::detail::without_think_blocks;
  EXPECT_EQ(without_think_blocks("B"), "B");
  EXPECT_EQ(without_think_blocks("<think>a</think>B<think>c</think> and D"), "B and D");
  EXPECT_EQ(without_think_blocks("x <think>y"), "x ");
  EXPECT_EQ(without_think_blocks("</think>B"), "</think>B");  // a stray close is text
  EXPECT_EQ(without_think_blocks(""), "");
}

TEST_F(DialectTest, TheModelListNamesWhatTheServerServes) {
  EXPECT_EQ(ChatClient(config()).list_models(2000), std::vector<std::string>{"served-vlm"});
}

// A model list that is not one (wrong shapes, not JSON, an error status) is a
// 502 naming the URL, read by the one bounded reader: never a crash.
TEST(ModelList, WhatIsNotAModelListIsAnUpstreamErrorNamingTheUrl) {
  httplib::Server server;
  std::string reply;
  int status = 200;
  server.Get("/v1/models", [&](const httplib::Request&, httplib::Response& res) {
    res.status = status;
    res.set_content(reply, "application/json");
  });
  const int port = server.bind_to_any_port("127.0.0.1");
  std::thread serving([&] { server.listen_after_bind(); });
  while (!server.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ClientConfig c;
  c.base_url = "http://127.0.0.1:" + std::to_string(port) + "/v1";
  c.model = "m";
  const std::string url = c.base_url + "/models";
  for (const std::string& body : {std::string(R"({"data": [{"id": 5}]})"), std::string(R"({"data": "m"})"),
                                  std::string(R"({"object": "list"})"), std::string("<html>"),
                                  std::string(R"({"data": [)") + std::string(100, '[')}) {
    reply = body;
    try {
      ChatClient(c).list_models(2000);
      ADD_FAILURE() << "accepted " << body;
    } catch (const Error& e) {
      EXPECT_EQ(e.status(), 502) << body;
      EXPECT_NE(std::string(e.what()).find("malformed model list from " + url), std::string::npos) << e.what();
    }
  }
  reply = R"({"error": {"message": "no such route", "type": "not_found"}})";
  status = 404;
  try {
    ChatClient(c).list_models(2000);
    ADD_FAILURE() << "accepted a 404";
  } catch (const Error& e) {
    EXPECT_EQ(e.status(), 502);
    EXPECT_EQ(e.details()["upstream_status"], 404);
    EXPECT_NE(std::string(e.what()).find("no such route"), std::string::npos) << e.what();
  }
  server.stop();
  serving.join();
}

}  // namespace
