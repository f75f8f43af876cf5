// The real ChatClient against the real mock-model-server process on loopback.
#include <gtest/gtest.h>

#include <cstdlib>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <thread>

// Before the mock (httplib brings resolv.h, whose _res macro breaks Eigen).
#include "wire/wire.h"
#include "closed_port.h"
#include "common/error.h"
#include "model/chat_client.h"
#include "mock_suite.h"

using graft::Error;
using graft::ErrorKind;
using graft::model::ChatClient;
using graft::model::ChatReply;
using graft::model::ChatRequest;
using graft::model::ClientConfig;
using graft::model::ContentPart;
using nlohmann::json;

namespace {

// Written here on purpose, not shared with the client: a test decoder that
// reused the encoder's tables would agree with any bug in them.
std::string base64_decode(const std::string& text) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  };
  std::string out;
  int bits = 0, buffer = 0;
  for (char c : text) {
    if (c == '=') break;
    const int v = value(c);
    if (v < 0) throw std::runtime_error("bad base64 character");
    buffer = ((buffer << 6) | v) & 0xFFFFFF;  // only the last 24 bits matter
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out += static_cast<char>((buffer >> bits) & 0xFF);
    }
  }
  return out;
}

std::string encode_image(const std::string& ext, int width, int height) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(40, 120, 200));
  image(cv::Rect(width / 4, height / 4, width / 4, height / 4)).setTo(cv::Scalar(0, 0, 255));
  std::vector<uchar> bytes;
  cv::imencode(ext, image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

ChatRequest question(const std::string& text) {
  ChatRequest request;
  request.system = "You answer spatial questions about a 3D scene.";
  request.user = {ContentPart::text(text)};
  return request;
}

// Runs `call` expecting a graft::Error; returns it.
template <typename F>
Error expect_error(F&& call) {
  try {
    call();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected a graft::Error";
  return Error(ErrorKind::Internal, "no error thrown");
}

// The backoff schedule a failed call reports in details.backoff_ms.
std::vector<long> backoff_of(const Error& e) {
  return graft::wire::to_json(e.details()).value("backoff_ms", std::vector<long>{999999});
}

class ChatClientTest : public mock_model::MockSuite<ChatClientTest> {
 protected:
  ClientConfig config() const {
    ClientConfig c;
    c.base_url = mock_->base_url();
    c.model = "test-vlm";
    c.connect_timeout_s = 1;
    c.attempt_timeout_s = 5;
    c.timeout_s = 10;
    c.retries = 2;
    c.backoff_base_s = 0.01;
    c.backoff_max_s = 0.2;
    return c;
  }

};

TEST_F(ChatClientTest, TextReplyAndWhatWasSent) {
  mock_->script(json::array({{{"text", "B. towel"}}}));
  ChatRequest request = question("Which object is closest to the mirror?");
  request.temperature = 0.0;
  request.max_tokens = 16;
  const ChatReply reply = ChatClient(config()).complete(request);

  EXPECT_EQ(reply.text, "B. towel");
  EXPECT_EQ(reply.finish_reason, "stop");
  EXPECT_EQ(reply.model, "test-vlm");
  EXPECT_TRUE(reply.tool_calls.empty());
  EXPECT_EQ(reply.attempts, 1);
  ASSERT_TRUE(reply.prompt_tokens && reply.completion_tokens);
  EXPECT_GT(*reply.prompt_tokens, 0);
  EXPECT_EQ(*reply.completion_tokens, 2);
  EXPECT_EQ(json::parse(reply.raw_body)["choices"][0]["message"]["content"], "B. towel");
  EXPECT_GT(reply.latency_ms, 0);

  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  const json& body = sent[0]["body"];
  EXPECT_EQ(body["model"], "test-vlm");
  EXPECT_EQ(body["stream"], false);
  EXPECT_EQ(body["temperature"], 0.0);
  EXPECT_EQ(body["max_tokens"], 16);
  EXPECT_FALSE(body.contains("tools"));
  ASSERT_EQ(body["messages"].size(), 2u);
  EXPECT_EQ(body["messages"][0]["role"], "system");
  EXPECT_EQ(body["messages"][0]["content"], "You answer spatial questions about a 3D scene.");
  EXPECT_EQ(body["messages"][1]["role"], "user");
  EXPECT_EQ(body["messages"][1]["content"][0]["type"], "text");
  EXPECT_EQ(body["messages"][1]["content"][0]["text"], "Which object is closest to the mirror?");
  EXPECT_EQ(sent[0]["headers"]["content-type"], "application/json");
  EXPECT_FALSE(sent[0]["headers"].contains("authorization"));
}

TEST_F(ChatClientTest, ToolCallWithArgumentsAsStringOrObject) {
  const json arguments = {{"class_a", "sofa"}, {"class_b", "tv"}};
  for (const std::string as : {"string", "object"}) {
    mock_->script(json::array(
        {{{"tool_call", {{"name", "distance"}, {"arguments", arguments}, {"arguments_as", as}}}}}));
    ChatRequest request = question("How far is the sofa from the tv?");
    request.tools = json::array(
        {{{"type", "function"},
          {"function", {{"name", "distance"}, {"parameters", {{"type", "object"}}}}}}});
    request.tool_choice = "auto";
    const ChatReply reply = ChatClient(config()).complete(request);

    const json raw_arguments =
        json::parse(reply.raw_body)["choices"][0]["message"]["tool_calls"][0]["function"]["arguments"];
    EXPECT_EQ(raw_arguments.is_string(), as == "string") << as;
    ASSERT_EQ(reply.tool_calls.size(), 1u) << as;
    EXPECT_EQ(reply.tool_calls[0].name, "distance");
    EXPECT_EQ(reply.tool_calls[0].arguments, arguments) << as;
    EXPECT_FALSE(reply.tool_calls[0].id.empty());
    EXPECT_EQ(reply.finish_reason, "tool_calls");
    EXPECT_EQ(reply.text, "");
  }
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[0]["body"]["tools"][0]["function"]["name"], "distance");
  EXPECT_EQ(sent[0]["body"]["tool_choice"], "auto");
}

TEST_F(ChatClientTest, ToolCallArgumentsThatAreNotJsonAreMalformed) {
  mock_->script(json::array({{{"tool_call", {{"name", "count"}, {"arguments", "{class: chair"}}}}}));
  const Error e = expect_error([&] { ChatClient(config()).complete(question("How many chairs?")); });
  EXPECT_EQ(e.kind(), ErrorKind::Upstream);
  EXPECT_NE(std::string(e.what()).find("malformed reply"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("tool_calls[0].function.arguments"), std::string::npos);
}

TEST_F(ChatClientTest, SecondTurnCarriesToolCallAndResult) {
  mock_->script(json::array({{{"tool_call", {{"name", "count"}, {"arguments", {{"class", "chair"}}}}}},
                             {{"text", "4"}}}));
  const ChatClient client(config());
  ChatRequest first = question("How many chairs are in the room?");
  first.tools = json::array({{{"type", "function"}, {"function", {{"name", "count"}}}}});
  const ChatReply call = client.complete(first);
  ASSERT_EQ(call.tool_calls.size(), 1u);

  ChatRequest second;
  second.system = first.system;
  second.history = json::array({graft::model::user_message(first.user),
                                graft::model::assistant_tool_calls_message(call.tool_calls),
                                graft::model::tool_result_message(call.tool_calls[0].id,
                                                                 R"({"class":"chair","count":4})")});
  second.tools = first.tools;
  const ChatReply answer = client.complete(second);
  EXPECT_EQ(answer.text, "4");

  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 2u);
  EXPECT_EQ(sent[1]["outcome"], "text");  // the mock accepted the turn as valid
  const json& messages = sent[1]["body"]["messages"];
  ASSERT_EQ(messages.size(), 4u);
  EXPECT_EQ(messages[2]["role"], "assistant");
  const json& echoed = messages[2]["tool_calls"][0];
  EXPECT_EQ(echoed["id"], call.tool_calls[0].id);
  ASSERT_TRUE(echoed["function"]["arguments"].is_string());
  EXPECT_EQ(json::parse(echoed["function"]["arguments"].get<std::string>()), json({{"class", "chair"}}));
  EXPECT_EQ(messages[3]["role"], "tool");
  EXPECT_EQ(messages[3]["tool_call_id"], call.tool_calls[0].id);
}

TEST_F(ChatClientTest, ImagesGoAsDataUrlsThatDecode) {
  mock_->script(json::array({{{"text", "A"}}}));
  ChatRequest request = question("Where is the stove?");
  request.user.push_back(ContentPart::image(encode_image(".png", 64, 48), "image/png"));
  request.user.push_back(ContentPart::image(encode_image(".jpg", 80, 60), "image/jpeg"));
  ChatClient(config()).complete(request);

  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["image_count"], 2);
  const json& parts = sent[0]["body"]["messages"][1]["content"];
  ASSERT_EQ(parts.size(), 3u);
  const std::vector<std::tuple<std::string, int, int>> expected = {{"image/png", 64, 48},
                                                                   {"image/jpeg", 80, 60}};
  for (size_t i = 0; i < expected.size(); ++i) {
    const auto& [mime, width, height] = expected[i];
    const json& part = parts[i + 1];
    ASSERT_EQ(part["type"], "image_url");
    const std::string url = part["image_url"]["url"];
    const std::string prefix = "data:" + mime + ";base64,";
    ASSERT_EQ(url.rfind(prefix, 0), 0u) << url.substr(0, 40);
    const std::string bytes = base64_decode(url.substr(prefix.size()));
    if (mime == "image/png") {
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    } else {
      EXPECT_EQ(bytes.substr(0, 3), std::string("\xFF\xD8\xFF", 3));
    }
    const cv::Mat decoded = cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(decoded.empty()) << mime;
    EXPECT_EQ(decoded.cols, width);
    EXPECT_EQ(decoded.rows, height);
  }
}

TEST_F(ChatClientTest, TooManyImagesIsRejectedBeforeSending) {
  ClientConfig c = config();
  c.max_images = 2;
  ChatRequest request = question("Describe the chair.");
  for (int i = 0; i < 3; ++i) {
    request.user.push_back(ContentPart::image(encode_image(".png", 8, 8), "image/png"));
  }
  const Error e = expect_error([&] { ChatClient(c).complete(request); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_EQ(e.kind(), graft::ErrorKind::BadArgument);
  EXPECT_NE(std::string(e.what()).find("max_images"), std::string::npos) << e.what();
  EXPECT_TRUE(mock_->requests().empty());
}

TEST_F(ChatClientTest, BadImagePartsAreRejectedBeforeSending) {
  ChatRequest gif = question("?");
  gif.user.push_back(ContentPart::image("GIF89a...", "image/gif"));
  Error e = expect_error([&] { ChatClient(config()).complete(gif); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_NE(std::string(e.what()).find("user part 1"), std::string::npos) << e.what();

  ChatRequest empty = question("?");
  empty.user.push_back(ContentPart::image("", "image/png"));
  e = expect_error([&] { ChatClient(config()).complete(empty); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_TRUE(mock_->requests().empty());
}

TEST_F(ChatClientTest, ApiKeyComesFromTheNamedEnvironmentVariable) {
  setenv("GRAFT_TEST_MLLM_KEY", "sk-test-123", 1);
  ClientConfig c = config();
  c.api_key_env = "GRAFT_TEST_MLLM_KEY";
  ChatClient(c).complete(question("Hello?"));
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0]["headers"]["authorization"], "Bearer sk-test-123");

  c.api_key_env = "GRAFT_TEST_MLLM_KEY_UNSET";
  unsetenv("GRAFT_TEST_MLLM_KEY_UNSET");
  const Error e = expect_error([&] { ChatClient client(c); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_NE(std::string(e.what()).find("GRAFT_TEST_MLLM_KEY_UNSET"), std::string::npos);
}

TEST_F(ChatClientTest, RejectedApiKeyIsAnUpstreamErrorNotRetried) {
  mock_model::MockProcess guarded({"--require-api-key", "right-key"});
  setenv("GRAFT_TEST_MLLM_WRONG_KEY", "wrong-key", 1);
  ClientConfig c = config();
  c.base_url = guarded.base_url();
  c.api_key_env = "GRAFT_TEST_MLLM_WRONG_KEY";
  const Error e = expect_error([&] { ChatClient(c).complete(question("Hello?")); });
  EXPECT_EQ(e.kind(), ErrorKind::Upstream);
  EXPECT_NE(std::string(e.what()).find("HTTP 401"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("invalid API key"), std::string::npos) << e.what();
  EXPECT_EQ(std::string(e.what()).find("wrong-key"), std::string::npos) << "the key leaked";
  EXPECT_EQ(guarded.chat_requests().size(), 1u);
}

// The mock would answer "late" after 20 s: an error at all means the client
// gave up on its own timeout, and with the deadline equal to one attempt's
// timeout there is no time left for a retry.
TEST_F(ChatClientTest, DelayBeyondTheTimeoutIs504WithinTheDeadline) {
  mock_->script(json::array({{{"fault", "delay"}, {"ms", 20000}, {"text", "late"}}}));
  ClientConfig c = config();
  c.attempt_timeout_s = 0.4;
  c.timeout_s = 0.4;
  const Error e = expect_error([&] { ChatClient(c).complete(question("Slow?")); });
  EXPECT_EQ(e.kind(), ErrorKind::UpstreamTimeout);
  EXPECT_EQ(e.kind(), graft::ErrorKind::UpstreamTimeout);
  EXPECT_NE(std::string(e.what()).find(mock_->base_url()), std::string::npos) << e.what();
  EXPECT_EQ(graft::wire::to_json(e.details())["attempts"], 1);
  EXPECT_EQ(backoff_of(e), std::vector<long>{});
}

TEST_F(ChatClientTest, TimeoutsAreRetriedButNeverPastTheDeadline) {
  mock_->set_default({{"fault", "delay"}, {"ms", 20000}, {"text", "late"}});
  ClientConfig c = config();
  c.attempt_timeout_s = 0.3;
  c.timeout_s = 1;
  c.retries = 50;
  const Error e = expect_error([&] { ChatClient(c).complete(question("Slow?")); });
  EXPECT_EQ(e.kind(), ErrorKind::UpstreamTimeout);
  const int attempts = graft::wire::to_json(e.details())["attempts"].get<int>();
  EXPECT_GE(attempts, 2);  // a timeout is worth another try
  // But the deadline cuts the retries: every attempt but the last waits out
  // its whole 300 ms before timing out (load only makes attempts longer), so
  // at most ceil(1000 / 300) = 4 attempts start before the 1000 ms deadline.
  EXPECT_LE(attempts, 4);
  // The waits between them: equal-jitter exponential backoff from 10 ms,
  // retry k waiting between half and all of 10 * 2^(k-1) ms.
  const std::vector<long> waits = backoff_of(e);
  ASSERT_EQ(waits.size(), static_cast<size_t>(attempts - 1));
  for (size_t k = 0; k < waits.size(); ++k) {
    const long full = 10L << k;
    EXPECT_GE(waits[k], full / 2) << "retry " << k + 1;
    EXPECT_LE(waits[k], full) << "retry " << k + 1;
  }
  // Under heavy load an attempt may time out before the mock has read it.
  EXPECT_LE(mock_->chat_requests().size(), static_cast<size_t>(attempts));
}

TEST_F(ChatClientTest, RateLimitedThenSuccess) {
  mock_->script(json::array({{{"fault", "status"}, {"status", 429}, {"retry_after", 0}},
                             {{"text", "C"}}}));
  const ChatReply reply = ChatClient(config()).complete(question("Which?"));
  EXPECT_EQ(reply.text, "C");
  EXPECT_EQ(reply.attempts, 2);
  EXPECT_EQ(reply.backoff_ms, std::vector<long>{0});  // Retry-After: 0 means now
  EXPECT_EQ(mock_->chat_requests().size(), 2u);
}

TEST_F(ChatClientTest, RetryAfterIsHonouredAsSent) {
  mock_->script(json::array({{{"fault", "status"}, {"status", 429}, {"retry_after", 1}},
                             {{"text", "A"}},
                             {{"fault", "status"}, {"status", 503}, {"retry_after", 3600}},
                             {{"text", "B"}}}));
  ClientConfig c = config();
  c.backoff_base_s = 0.001;
  c.backoff_max_s = 0.05;
  const ChatReply honoured = ChatClient(c).complete(question("Which?"));
  EXPECT_EQ(honoured.text, "A");
  // Waited the second the server asked for, not the 1 ms backoff nor the 50 ms cap.
  EXPECT_EQ(honoured.backoff_ms, std::vector<long>{1000});
  EXPECT_EQ(mock_->chat_requests().size(), 2u);

  // An hour does not fit in the call's deadline: no retry sooner than asked.
  const Error e = expect_error([&] { ChatClient(c).complete(question("Which?")); });
  EXPECT_EQ(graft::wire::to_json(e.details())["attempts"], 1);
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_status"], 503);
  EXPECT_EQ(mock_->chat_requests().size(), 3u);
}

TEST_F(ChatClientTest, ServerErrorsExhaustTheRetries) {
  mock_->set_default({{"fault", "status"}, {"status", 500}, {"message", "CUDA out of memory"}});
  const Error e = expect_error([&] { ChatClient(config()).complete(question("Which?")); });
  EXPECT_EQ(e.kind(), ErrorKind::Upstream);
  EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
  const std::string message = e.what();
  EXPECT_NE(message.find("HTTP 500"), std::string::npos) << message;
  EXPECT_NE(message.find("CUDA out of memory"), std::string::npos) << message;
  EXPECT_NE(message.find(mock_->base_url()), std::string::npos) << message;
  EXPECT_EQ(graft::wire::to_json(e.details())["attempts"], 3);
  EXPECT_EQ(graft::wire::to_json(e.details())["upstream_status"], 500);
  // No Retry-After: backoff from 10 ms, the second wait drawn from twice the first's range.
  const std::vector<long> waits = backoff_of(e);
  ASSERT_EQ(waits.size(), 2u);
  EXPECT_GE(waits[0], 5);
  EXPECT_LE(waits[0], 10);
  EXPECT_GE(waits[1], 10);
  EXPECT_LE(waits[1], 20);
  EXPECT_EQ(mock_->chat_requests().size(), 3u);  // 1 + retries
}

TEST_F(ChatClientTest, ClientErrorsInBothShapesSurfaceTheirMessageWithoutRetry) {
  const std::vector<std::pair<std::string, std::string>> shapes = {
      {"openai", "Invalid image URL"}, {"vllm", "This model's maximum context length is 4096 tokens"}};
  for (const auto& [shape, text] : shapes) {
    mock_->reset();
    mock_->script(json::array({{{"fault", "status"}, {"status", 400}, {"error_shape", shape}, {"message", text}}}));
    const Error e = expect_error([&] { ChatClient(config()).complete(question("Which?")); });
    EXPECT_EQ(e.kind(), ErrorKind::Upstream) << shape;
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("\"object\""), std::string::npos) << "raw body shown: " << e.what();
    EXPECT_EQ(mock_->chat_requests().size(), 1u) << shape;
  }
}

TEST_F(ChatClientTest, MalformedRepliesAre502) {
  const std::vector<std::string> bodies = {
      "",                                   // the mock's default: truncated JSON
      R"({"id": "x", "object": "chat.completion"})",  // JSON without choices
      R"({"choices": [{"message": {"content": 7}}]})"};
  for (const std::string& body : bodies) {
    mock_->reset();
    json fault = {{"fault", "malformed"}};
    if (!body.empty()) fault["body"] = body;
    mock_->script(json::array({fault}));
    const Error e = expect_error([&] { ChatClient(config()).complete(question("Which?")); });
    EXPECT_EQ(e.kind(), ErrorKind::Upstream) << body;
    EXPECT_NE(std::string(e.what()).find("malformed reply"), std::string::npos) << e.what();
    EXPECT_EQ(mock_->chat_requests().size(), 1u);
  }
}

TEST_F(ChatClientTest, RepliesInOtherServersDialectsAreRead) {
  // Content as text parts, and an Ollama-style tool call with no id and object arguments.
  mock_->script(json::array(
      {{{"fault", "malformed"},
        {"body", R"({"choices":[{"message":{"role":"assistant","content":[{"type":"text","text":"front-"},{"type":"text","text":"left"}]},"finish_reason":"stop"}]})"}},
       {{"fault", "malformed"},
        {"body", R"({"choices":[{"message":{"role":"assistant","content":"","tool_calls":[{"function":{"name":"room","arguments":{}}}]}}]})"}}}));
  const ChatClient client(config());
  const ChatReply parts = client.complete(question("Which way?"));
  EXPECT_EQ(parts.text, "front-left");
  EXPECT_FALSE(parts.prompt_tokens.has_value());  // no usage sent
  const ChatReply ollama = client.complete(question("How big is the room?"));
  ASSERT_EQ(ollama.tool_calls.size(), 1u);
  EXPECT_EQ(ollama.tool_calls[0].name, "room");
  EXPECT_EQ(ollama.tool_calls[0].id, "call_0");
  EXPECT_EQ(ollama.tool_calls[0].arguments, json::object());
  EXPECT_EQ(ollama.finish_reason, "");
}

TEST_F(ChatClientTest, DroppedConnectionIsRetried) {
  mock_->script(json::array({{{"fault", "drop"}}, {{"text", "D"}}}));
  const ChatReply reply = ChatClient(config()).complete(question("Which?"));
  EXPECT_EQ(reply.text, "D");
  EXPECT_EQ(reply.attempts, 2);
}

TEST_F(ChatClientTest, ConnectionDroppedEveryTimeIs502) {
  mock_->set_default({{"fault", "drop"}});
  ClientConfig c = config();
  c.retries = 1;
  const Error e = expect_error([&] { ChatClient(c).complete(question("Which?")); });
  EXPECT_EQ(e.kind(), ErrorKind::Upstream);
  EXPECT_NE(std::string(e.what()).find("closed the connection"), std::string::npos) << e.what();
  EXPECT_EQ(mock_->chat_requests().size(), 2u);
}

TEST_F(ChatClientTest, ARefusedConnectionIsRetriedUntilTheDeadlineThen502NamingIt) {
  const graft::testing::ClosedPort refused;  // held for the whole test
  ClientConfig c = config();
  c.base_url = "http://127.0.0.1:" + std::to_string(refused.port()) + "/v1";
  c.timeout_s = 0.3;
  c.retries = 0;  // a refused connection is bounded by the deadline, not the retry count
  const Error e = expect_error([&] { ChatClient(c).complete(question("Anyone?")); });
  EXPECT_EQ(e.kind(), ErrorKind::Upstream);
  EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream);
  EXPECT_NE(std::string(e.what()).find(c.base_url + "/chat/completions"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("connection refused"), std::string::npos) << e.what();
  EXPECT_GT(graft::wire::to_json(e.details())["attempts"].get<int>(), 1);
  for (const long wait : backoff_of(e)) EXPECT_LE(wait, static_cast<long>(c.backoff_max_s * 1000));
}

TEST_F(ChatClientTest, AServerThatStartsListeningWithinTheDeadlineAnswers) {
  // A model server restarting: its port refuses connections, then listens again.
  int port = 0;
  {
    const graft::testing::ClosedPort reserved;
    port = reserved.port();
  }
  ClientConfig c = config();
  c.base_url = "http://127.0.0.1:" + std::to_string(port) + "/v1";
  c.retries = 0;
  std::unique_ptr<mock_model::MockProcess> restarted;
  std::thread restart([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    restarted = std::make_unique<mock_model::MockProcess>(std::vector<std::string>{"--port", std::to_string(port)});
  });
  const ChatReply reply = ChatClient(c).complete(question("Up again?"));
  restart.join();
  EXPECT_EQ(reply.text, "mock reply");  // the restarted server's default
  EXPECT_GT(reply.attempts, 1);
  EXPECT_EQ(restarted->chat_requests().size(), 1u);
}

TEST_F(ChatClientTest, CallsInTurnShareOneConnection) {
  const ChatClient client(config());
  for (int i = 0; i < 3; ++i) client.complete(question("Again?"));
  ClientConfig fresh = config();
  fresh.reuse_connections = false;
  const ChatClient unpooled(fresh);
  for (int i = 0; i < 2; ++i) unpooled.complete(question("Again?"));
  const json sent = mock_->chat_requests();
  ASSERT_EQ(sent.size(), 5u);
  EXPECT_EQ(sent[0]["remote_port"], sent[1]["remote_port"]);
  EXPECT_EQ(sent[1]["remote_port"], sent[2]["remote_port"]);
  EXPECT_NE(sent[3]["remote_port"], sent[4]["remote_port"]);
}

TEST_F(ChatClientTest, ConcurrentCallsEachGetOneScriptedReply) {
  constexpr int kThreads = 8, kCallsEach = 5;
  json script = json::array();
  for (int i = 0; i < kThreads * kCallsEach; ++i) script.push_back({{"text", "r" + std::to_string(i)}});
  mock_->script(script);
  const ChatClient client(config());
  std::mutex mutex;
  std::multiset<std::string> replies;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&] {
      for (int i = 0; i < kCallsEach; ++i) {
        const std::string text = client.complete(question("Which?")).text;
        std::lock_guard<std::mutex> lock(mutex);
        replies.insert(text);
      }
    });
  }
  for (auto& t : threads) t.join();
  std::multiset<std::string> expected;
  for (const json& item : script) expected.insert(item["text"].get<std::string>());
  EXPECT_EQ(replies, expected);
  EXPECT_EQ(mock_->pending_script(), 0u);
}

TEST(ChatClientConfig, BadSettingsNameTheField) {
  ClientConfig c;
  c.model = "m";
  c.base_url = "127.0.0.1:8000/v1";
  Error e = expect_error([&] { ChatClient client(c); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
  EXPECT_NE(std::string(e.what()).find("model.base_url"), std::string::npos);

  c.base_url = "http://127.0.0.1:8000/v1/";
  c.model = "";
  e = expect_error([&] { ChatClient client(c); });
  EXPECT_NE(std::string(e.what()).find("model.model"), std::string::npos);

  c.model = "m";
  c.timeout_s = 0;
  e = expect_error([&] { ChatClient client(c); });
  EXPECT_NE(std::string(e.what()).find("model.timeout_s"), std::string::npos);

  c.timeout_s = 1;
  EXPECT_EQ(ChatClient(c).endpoint(), "http://127.0.0.1:8000/v1/chat/completions");
}

TEST(ChatClientConfig, EmptyRequestIsRejected) {
  ClientConfig c;
  c.model = "m";
  const Error e = expect_error([&] { ChatClient(c).request_body(ChatRequest{}); });
  EXPECT_EQ(e.kind(), ErrorKind::BadArgument);
}

}  // namespace
