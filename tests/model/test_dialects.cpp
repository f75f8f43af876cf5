// How real model servers differ, against the real mock-model-server process:
// OpenAI's retry-after-ms, a Retry-After longer than our own backoff cap,
// attempts shorter than the call so a timeout leaves room for the retry,
// upstream 4xx messages and types kept, reasoning models' <think> blocks, and
// the model list a readiness check reads.
#include <gtest/gtest.h>
// Before httplib: its resolv.h defines _res, which breaks Eigen.
#include "wire/wire.h"
#include <httplib.h>

#include <thread>

#include "common/error.h"
#include "model/chat_client.h"
#include "mock_suite.h"
#include "model/dialect_wire.h"
#include "model/wire_format.h"

using graft::Error;
using graft::ErrorKind;
using graft::model::ChatClient;
using graft::model::ChatRequest;
using graft::model::ClientConfig;
using graft::model::ContentPart;
using nlohmann::json;

namespace {

class DialectTest : public mock_model::MockSuite<DialectTest> {
 public:
  static std::vector<std::string> mock_args() { return {"--model", "served-vlm"}; }
  static ChatRequest question() {
    ChatRequest request;
    request.user = {ContentPart::text("Which?")};
    return request;
  }

 protected:
  static ClientConfig config() {
    ClientConfig c;
    c.base_url = mock_->base_url();
    c.model = "served-vlm";
    c.connect_timeout_s = 1;
    c.attempt_timeout_s = 5;
    c.timeout_s = 8;
    c.retries = 2;
    c.backoff_base_s = 0.001;
    c.backoff_max_s = 0.02;  // our own backoff is tiny: any longer wait came from the server
    return c;
  }
  static Error error_of_request(const ClientConfig& c, const ChatRequest& request) {
    try {
      ChatClient(c).complete(request);
    } catch (const Error& e) {
      return e;
    }
    ADD_FAILURE() << "expected an error";
    return Error(ErrorKind::Internal, "none");
  }
  static Error error_of(const ClientConfig& c) { return error_of_request(c, question()); }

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
  EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
  EXPECT_EQ(graft::wire::to_json(e.details())["attempts"], 1);
  EXPECT_EQ(graft::wire::to_json(e.details())["retry_after_ms"], 3600000);
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_type"], "rate_limit_error");
  EXPECT_EQ(mock_->chat_requests().size(), 1u);
}

TEST_F(DialectTest, AnAttemptThatTimesOutLeavesRoomForTheRetry) {
  ClientConfig c = config();
  c.attempt_timeout_s = 0.4;  // per attempt, of a 8 s call
  mock_->script(json::array({{{"fault", "delay"}, {"ms", 3000}, {"text", "late"}}, {{"text", "D"}}}));
  const auto reply = ChatClient(c).complete(question());
  EXPECT_EQ(reply.text, "D");
  EXPECT_EQ(reply.attempts, 2);
}

TEST_F(DialectTest, UpstreamClientErrorsKeepTheirMessageAndTypeAndAreNotRetried) {
  mock_->set_default({{"fault", "status"}, {"status", 400}, {"message", "At most 8 image(s) may be provided in one request."}});
  const Error e = error_of(config());
  EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_status"], 400);
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_message"], "At most 8 image(s) may be provided in one request.");
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_type"], "invalid_request_error");
  EXPECT_NE(std::string(e.what()).find("At most 8 image(s)"), std::string::npos) << e.what();
  EXPECT_EQ(mock_->chat_requests().size(), 1u);
  // vLLM's older top-level shape: the type is read from there.
  mock_->set_default({{"fault", "status"}, {"status", 400}, {"error_shape", "vllm"}, {"message", "bad model"}});
  const Error v = error_of(config());
  EXPECT_EQ(graft::wire::to_json(v.details())["upstream_message"], "bad model");
  EXPECT_EQ(graft::wire::to_json(v.details())["upstream_type"], "BadRequestError");
}

TEST_F(DialectTest, ThinkBlocksAreNotPartOfTheAnswer) {
  mock_->script(json::array({{{"text", "<think>The sofa is left of the tv, so...</think>\n\nC. front-left"}}}));
  EXPECT_EQ(ChatClient(config()).complete(question()).text, "C. front-left");
  // Cut off while thinking: no answer at all rather than half a thought.
  mock_->script(json::array({{{"text", "<think>First, the stove is"}}}));
  EXPECT_EQ(ChatClient(config()).complete(question()).text, "");
}

TEST(ThinkBlocks, EveryBlockGoesAndTheRestIsKeptInOrder) {
  using graft::model::detail::split_reasoning;
  EXPECT_EQ(split_reasoning("B").answer, "B");
  EXPECT_EQ(split_reasoning("<think>a</think>B<think>c</think> and D").answer, "B and D");
  EXPECT_EQ(split_reasoning("<think>a</think>B<think>c</think> and D").reasoning, "ac");
  EXPECT_EQ(split_reasoning("x <think>y").answer, "x ");
  EXPECT_EQ(split_reasoning("").answer, "");
  // A lone close: the template opened the block in the prompt, so what comes
  // before it is reasoning (as vLLM's reasoning parsers read it).
  EXPECT_EQ(split_reasoning("so the sofa is left</think>\n\nB").answer, "B");
  EXPECT_EQ(split_reasoning("so the sofa is left</think>\n\nB").reasoning, "so the sofa is left");
  EXPECT_EQ(split_reasoning("</think>B", false).answer, "</think>B");  // a dialect that does not expect it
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
      EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream) << body;
      EXPECT_NE(std::string(e.what()).find("malformed model list from " + url), std::string::npos) << e.what();
    }
  }
  reply = R"({"error": {"message": "no such route", "type": "not_found"}})";
  status = 404;
  try {
    ChatClient(c).list_models(2000);
    ADD_FAILURE() << "accepted a 404";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
    EXPECT_EQ(graft::wire::to_json(e.details())["upstream_status"], 404);
    EXPECT_NE(std::string(e.what()).find("no such route"), std::string::npos) << e.what();
  }
  server.stop();
  serving.join();
}

// ------------------------------------------------------------- dialects --
// Replies as each server documents them, replayed through the mock; and what
// each dialect sends.

ClientConfig in_dialect(ClientConfig c, const std::string& dialect) {
  c.dialect = dialect;
  return c;
}

ChatRequest bounded_question() {
  ChatRequest request = DialectTest::question();
  request.temperature = 0.0;
  request.max_tokens = 64;
  return request;
}

json completion(const json& message, const std::string& finish) {
  return {{"id", "chatcmpl-1"}, {"object", "chat.completion"}, {"created", 1}, {"model", "served-vlm"},
          {"choices", json::array({{{"index", 0}, {"message", message}, {"finish_reason", finish}}})},
          {"usage", {{"prompt_tokens", 20}, {"completion_tokens", 64}, {"total_tokens", 84}}}};
}

TEST_F(DialectTest, VllmWithoutAReasoningParserLeavesALoneCloseTagAndItsThoughtsGo) {
  // DeepSeek-R1 / QwQ / Qwen3-Thinking: <think> is in the prompt, so the text starts mid-thought.
  mock_->script(json::array({{{"raw", completion({{"role", "assistant"},
                                                  {"content", "The sofa is west of the tv, so left.\n</think>\n\nB"}},
                                                 "stop")}}}));
  const auto reply = ChatClient(in_dialect(config(), "vllm")).complete(bounded_question());
  EXPECT_EQ(reply.text, "B");
  EXPECT_EQ(reply.reasoning, "The sofa is west of the tv, so left.\n");
}

TEST_F(DialectTest, VllmWithAReasoningParserSendsTheThoughtsApart) {
  // --reasoning-parser: reasoning_content (vLLM 0.8-0.10), reasoning (later releases).
  for (const std::string field : {"reasoning_content", "reasoning"}) {
    mock_->script(json::array(
        {{{"raw", completion({{"role", "assistant"}, {"content", "\n\nC"}, {field, "Counting the chairs..."}}, "stop")}}}));
    const auto reply = ChatClient(in_dialect(config(), "vllm")).complete(bounded_question());
    EXPECT_EQ(reply.text, "C") << field;
    EXPECT_EQ(reply.reasoning, "Counting the chairs...") << field;
  }
}

TEST_F(DialectTest, ACutOffReplyWithNothingLeftIsA502NamingMaxTokens) {
  // A reasoning parser's reply cut off while thinking: content null, all of it reasoning.
  mock_->script(json::array(
      {{{"raw", completion({{"role", "assistant"}, {"content", nullptr}, {"reasoning_content", "First, the stove"}},
                           "length")}}}));
  const Error e = error_of_request(in_dialect(config(), "vllm"), bounded_question());
  EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
  EXPECT_NE(std::string(e.what()).find("model.max_tokens (now 64)"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("still thinking"), std::string::npos) << e.what();
  EXPECT_EQ(graft::wire::to_json(e.details())["finish_reason"], "length");
  EXPECT_EQ(graft::wire::to_json(e.details())["max_tokens"], 64);
  // Without a parser: an unclosed <think> block, nothing after it.
  mock_->script(json::array({{{"text", "<think>First, the stove is"}, {"finish_reason", "length"}}}));
  EXPECT_EQ(graft::wire::to_json(error_of_request(config(), bounded_question()).details())["finish_reason"], "length");
  // An answer that was cut short but is there is read in every dialect but openai-reasoning.
  mock_->script(json::array({{{"text", "B. Because the sofa"}, {"finish_reason", "length"}}}));
  EXPECT_EQ(ChatClient(config()).complete(bounded_question()).text, "B. Because the sofa");
  mock_->script(json::array({{{"text", "B. Because the sofa"}, {"finish_reason", "length"}}}));
  EXPECT_NE(std::string(error_of_request(in_dialect(config(), "openai-reasoning"), bounded_question()).what())
                .find("mid-answer"),
            std::string::npos);
}

TEST_F(DialectTest, OpenAIReasoningModelsGetMaxCompletionTokensAndNoTemperature) {
  mock_->script(json::array({{{"raw", completion({{"role", "assistant"}, {"content", "B"}, {"refusal", nullptr},
                                                  {"annotations", json::array()}},
                                                 "stop")}}}));
  const auto reply = ChatClient(in_dialect(config(), "openai-reasoning")).complete(bounded_question());
  EXPECT_EQ(reply.text, "B");
  const json sent = mock_->chat_requests()[0]["body"];
  EXPECT_EQ(sent["max_completion_tokens"], 64);
  EXPECT_FALSE(sent.contains("max_tokens"));
  EXPECT_FALSE(sent.contains("temperature"));
  // The default dialect sends both, as every other server expects.
  mock_->reset();
  ChatClient(config()).complete(bounded_question());
  EXPECT_EQ(mock_->chat_requests()[0]["body"]["max_tokens"], 64);
  EXPECT_EQ(mock_->chat_requests()[0]["body"]["temperature"], 0.0);
}

TEST_F(DialectTest, LlamaCppReasoningContentAndThinkBlocksAreBothRead) {
  // --reasoning-format deepseek (the default) fills reasoning_content; none leaves the tags.
  mock_->script(json::array(
      {{{"raw", completion({{"role", "assistant"}, {"content", "A"}, {"reasoning_content", "Hmm."}}, "stop")}},
       {{"raw", completion({{"role", "assistant"}, {"content", "<think>\nHmm.\n</think>\n\nA"}}, "stop")}}}));
  const ChatClient client(in_dialect(config(), "llama.cpp"));
  EXPECT_EQ(client.complete(bounded_question()).text, "A");
  const auto tagged = client.complete(bounded_question());
  EXPECT_EQ(tagged.text, "A");
  EXPECT_EQ(tagged.reasoning, "\nHmm.\n");
}

json routing_tools() {
  const json parameters = {{"type", "object"}, {"properties", {{"class", {{"type", "string"}}}}}};
  const json function = {{"name", "count"}, {"description", "Counts the objects of a class."}, {"parameters", parameters}};
  return json::array({{{"type", "function"}, {"function", function}}});
}

ChatRequest routing_question() {
  ChatRequest request = DialectTest::question();
  request.system = "Choose one module.";
  request.tools = routing_tools();
  request.tool_choice = "auto";
  return request;
}

TEST_F(DialectTest, ARefusalOfToolsSwitchesToTheJsonPromptForGood) {
  // vLLM started without --enable-auto-tool-choice, in its own words.
  mock_->script(json::array(
      {{{"fault", "status"}, {"status", 400},
        {"message", "\"auto\" tool choice requires --enable-auto-tool-choice and --tool-call-parser to be set"}},
       {{"text", "```json\n{\"name\": \"count\", \"arguments\": {\"class\": \"chair\"}}\n```"}},
       {{"text", "{\"name\": \"count\", \"arguments\": {\"class\": \"sofa\"}}"}}}));
  const ChatClient client(in_dialect(config(), "vllm"));
  const auto reply = client.complete(routing_question());
  ASSERT_EQ(reply.tool_calls.size(), 1u);
  EXPECT_EQ(reply.tool_calls[0].name, "count");
  EXPECT_EQ(reply.tool_calls[0].arguments, json({{"class", "chair"}}));
  EXPECT_TRUE(reply.tools_by_prompt);
  EXPECT_EQ(reply.attempts, 2);
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_TRUE(sent[0]["body"].contains("tools"));
  EXPECT_FALSE(sent[1]["body"].contains("tools"));
  EXPECT_FALSE(sent[1]["body"].contains("tool_choice"));
  const std::string system = sent[1]["body"]["messages"][0]["content"];
  EXPECT_NE(system.find("Choose one module."), std::string::npos) << system;
  EXPECT_NE(system.find("- count: Counts the objects of a class."), std::string::npos) << system;
  // Learnt: the next call goes straight to the prompt.
  EXPECT_TRUE(client.tools_by_prompt());
  EXPECT_EQ(client.complete(routing_question()).tool_calls[0].arguments, json({{"class", "sofa"}}));
  EXPECT_EQ(mock_->chat_requests().size(), 3u);
}

TEST_F(DialectTest, PromptRoutingWritesEarlierToolTurnsAsText) {
  ClientConfig c = config();
  c.tool_calls = false;  // set, not learnt
  ChatRequest final_turn = DialectTest::question();
  final_turn.history = json::array({graft::model::user_message({ContentPart::text("How many chairs?")}),
                                    graft::model::assistant_tool_calls_message({{"call_7", "count", {{"class", "chair"}}}}),
                                    graft::model::tool_result_message("call_7", "{\"count\": 4}")});
  mock_->script(json::array({{{"text", "4"}}}));
  EXPECT_EQ(ChatClient(c).complete(final_turn).text, "4");
  const json messages = mock_->chat_requests()[0]["body"]["messages"];
  ASSERT_EQ(messages.size(), 3u) << messages.dump();  // user, assistant, user (the result merged into the question)
  EXPECT_EQ(messages[1]["content"], R"({"arguments":{"class":"chair"},"name":"count"})");
  EXPECT_FALSE(messages[1].contains("tool_calls"));
  EXPECT_EQ(messages[2]["role"], "user");
  EXPECT_EQ(messages[2]["content"][0]["text"], "Result of the call: {\"count\": 4}");
  EXPECT_EQ(messages[2]["content"][1]["text"], "Which?");
}

TEST_F(DialectTest, OllamaSpeaksItsNativeApiWithTheContextSize) {
  ClientConfig c = in_dialect(config(), "ollama");
  c.context_tokens = 16384;
  // Ollama's /api/chat reply: message.thinking, done_reason, eval counts.
  mock_->script(json::array({{{"raw", {{"model", "served-vlm"}, {"created_at", "2025-06-01T10:00:00.000Z"},
                                       {"message", {{"role", "assistant"}, {"content", "B"}, {"thinking", "Left of it."}}},
                                       {"done", true}, {"done_reason", "stop"}, {"total_duration", 5000000},
                                       {"prompt_eval_count", 26}, {"eval_count", 12}}}}}));
  ChatRequest request = bounded_question();
  request.user.push_back(ContentPart::image("\x89PNG-bytes", "image/png"));
  const auto reply = ChatClient(c).complete(request);
  EXPECT_EQ(reply.text, "B");
  EXPECT_EQ(reply.reasoning, "Left of it.");
  EXPECT_EQ(reply.prompt_tokens, 26);
  const json sent = mock_->chat_requests()[0];
  EXPECT_EQ(sent["path"], "/api/chat");
  EXPECT_EQ(sent["body"]["options"], json({{"num_ctx", 16384}, {"num_predict", 64}, {"temperature", 0.0}}));
  EXPECT_EQ(sent["body"]["stream"], false);
  EXPECT_EQ(sent["body"]["messages"][0]["content"], "Which?");
  EXPECT_EQ(sent["body"]["messages"][0]["images"], json::array({"iVBORy1ieXRlcw=="}));
  // A native tool call (arguments an object, no id), and a cut-off reply.
  mock_->script(json::array({{{"tool_call", {{"name", "count"}, {"arguments", {{"class", "chair"}}}}}},
                             {{"text", ""}, {"finish_reason", "length"}}}));
  c.context_tokens = 0;  // the server's own (OLLAMA_CONTEXT_LENGTH): no num_ctx
  const ChatClient client(c);
  ChatRequest routed = routing_question();
  const auto called = client.complete(routed);
  ASSERT_EQ(called.tool_calls.size(), 1u);
  EXPECT_EQ(called.tool_calls[0].arguments, json({{"class", "chair"}}));
  EXPECT_FALSE(mock_->chat_requests()[1]["body"]["options"].contains("num_ctx"));
  EXPECT_FALSE(mock_->chat_requests()[1]["body"].contains("tool_choice"));
  EXPECT_EQ(graft::wire::to_json(error_of_request(c, bounded_question()).details())["finish_reason"], "length");
}

TEST_F(DialectTest, AnOllamaModelWithoutToolsIsRoutedByThePrompt) {
  mock_->script(json::array({{{"fault", "status"}, {"status", 400},
                              {"body", R"({"error":"registry.ollama.ai/library/llava:latest does not support tools"})"}},
                             {{"text", "{\"name\": \"count\", \"arguments\": {}}"}}}));
  const auto reply = ChatClient(in_dialect(config(), "ollama")).complete(routing_question());
  ASSERT_EQ(reply.tool_calls.size(), 1u);
  EXPECT_EQ(reply.tool_calls[0].name, "count");
  EXPECT_FALSE(mock_->chat_requests()[1]["body"].contains("tools"));
}

TEST(ToolCallInText, OnlyAnObjectNamingAnOfferedFunctionIsACall) {
  using graft::model::detail::tool_call_in_text;
  const json tools = routing_tools();
  EXPECT_FALSE(tool_call_in_text("B", tools, {}));
  EXPECT_FALSE(tool_call_in_text(R"({"name": "delete_everything", "arguments": {}})", tools, {}));
  EXPECT_FALSE(tool_call_in_text(R"({"name": "count", "arguments": [1]})", tools, {}));
  EXPECT_FALSE(tool_call_in_text(R"({"name": "count", "arguments": {)", tools, {}));
  const auto call = tool_call_in_text(R"(I will count. {"name": "count", "arguments": {"class": "a } b"}} done)", tools, {});
  ASSERT_TRUE(call);
  EXPECT_EQ(call->arguments, json({{"class", "a } b"}}));
}

TEST(Dialects, UnknownNamesAreRefusedNamingTheKnownOnes) {
  ClientConfig c;
  c.model = "m";
  c.dialect = "tgi";
  try {
    ChatClient client(c);
    ADD_FAILURE() << "accepted dialect tgi";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
    EXPECT_NE(std::string(e.what()).find("openai, openai-reasoning, vllm, llama.cpp, ollama"), std::string::npos)
        << e.what();
  }
}

}  // namespace
