// Model calls against their own limits, through the real graft-server binary
// and a real mock model server whose replies wait until the test releases
// them (so no outcome depends on how long anything takes): calls beyond
// model.max_concurrent wait in a bounded queue, calls beyond model.max_queue
// get a fast 429 with Retry-After, time queued counts against
// model.timeout_s, and cheap routes are served while every model place is
// taken.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kSampleScene = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";
const json kBevQuestion = sample_bev_question();
// Long enough that only a hung server reaches it; never a bound on speed.
constexpr int kHangGuardS = 30;

struct Outcome {
  int status = 0;
  std::string type;
  std::string message;
  std::string retry_after;
};

class ModelGateTest : public ::testing::Test {
 protected:
  void start(const json& model_settings) {
    dir_ = make_temp_dir("model_gate");
    json model = model_settings;
    model["base_url"] = mock_.base_url();
    model["api_key_env"] = "GRAFT_TEST_UNSET_KEY";
    if (!model.contains("retries")) model["retries"] = 0;
    write_config(dir_ / "graft.json", {{"model", model}, {"server", {{"threads", 4}}}});
    server_ = std::make_unique<ServerProcess>(
        std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", (dir_ / "graft.json").string(), "--scenes",
                                 kSampleScene, "--port", "0"},
        dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }

  Outcome answer(const json& question = kBevQuestion) {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(kHangGuardS, 0);
    const auto result = client.Post("/v1/answer", question.dump(), "application/json");
    Outcome out;
    if (!result) return out;
    out.status = result->status;
    const json body = json::parse(result->body, nullptr, false);
    if (body.is_object() && body.contains("error")) {
      out.type = body["error"].value("type", "");
      out.message = body["error"].value("message", "");
    }
    out.retry_after = result->get_header_value("Retry-After");
    return out;
  }

  // Polls until `done` holds; false at the hang guard.
  template <typename Done>
  static bool wait_for(Done done) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(kHangGuardS);
    while (!done()) {
      if (std::chrono::steady_clock::now() > give_up) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
  }

  // Model calls waiting for a place, as GET /metrics reports them.
  int queued() {
    httplib::Client client("127.0.0.1", server_->port());
    const auto result = client.Get("/metrics");
    const std::string gauge = "\ngraft_model_calls_queued ";
    const auto at = result ? result->body.find(gauge) : std::string::npos;
    return at == std::string::npos ? -1 : std::atoi(result->body.c_str() + at + gauge.size());
  }

  mock_model::MockProcess mock_;
  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

// 2 places, 2 in the queue, 8 callers: 4 answered, 4 refused at once with 429
// and Retry-After, none of the refused reaching the model; /health and a tool
// call are served while the model holds its two calls (until released).
TEST_F(ModelGateTest, CallsBeyondTheQueueGetRateLimitedAndCheapRoutesStayServed) {
  start({{"max_concurrent", 2}, {"max_queue", 2}, {"timeout_s", 60}});
  mock_.set_default({{"fault", "hold"}, {"text", "(C) front-left."}});

  constexpr int kCallers = 8;
  std::vector<Outcome> outcomes(kCallers);
  std::atomic<int> answered{0}, refused{0};
  std::vector<std::thread> callers;
  for (int i = 0; i < kCallers; ++i) {
    callers.emplace_back([&, i] {
      outcomes[i] = answer();
      ++(outcomes[i].status == 429 ? refused : answered);
    });
  }
  ASSERT_TRUE(wait_for([&] { return refused == kCallers - 4; })) << server_->log();
  ASSERT_TRUE(wait_for([&] { return mock_.held() == 2; }));

  httplib::Client cheap("127.0.0.1", server_->port());
  cheap.set_read_timeout(kHangGuardS, 0);
  EXPECT_EQ(get(cheap, "/health").status, 200);
  const Reply count = post(cheap, "/v1/scenes/apartment/tools/count", json{{"class", "chair"}});
  EXPECT_EQ(count.status, 200) << count.raw;
  EXPECT_EQ(answered.load(), 0) << "a model call ended before its release";
  EXPECT_EQ(mock_.chat_requests().size(), 2u) << "the queued calls wait for a place";
  EXPECT_EQ(queued(), 2);

  mock_.release(4);  // the two in flight, then the two queued as they reach the model
  for (auto& caller : callers) caller.join();
  int ok = 0;
  for (const Outcome& o : outcomes) {
    if (o.status == 200) {
      ++ok;
      continue;
    }
    EXPECT_EQ(o.status, 429);
    EXPECT_EQ(o.type, "rate_limit_error");
    EXPECT_FALSE(o.retry_after.empty()) << "a 429 says when to retry";
    EXPECT_GE(std::atoi(o.retry_after.c_str()), 1) << o.retry_after;
  }
  EXPECT_EQ(ok, 4) << "2 in flight and 2 queued are answered";
  EXPECT_EQ(mock_.chat_requests().size(), 4u) << "refused calls never reach the model";
}

// One place. A holds it with a model-routed answer: its first call's first
// attempt is held until model.attempt_timeout_s ends it, the retry routes to a
// tool, and the answer's second call (a deadline of its own) is held until
// released. B queues behind A meanwhile, and its model.timeout_s, counted from
// when it began to wait, ends while A still holds the place: a 504 from the
// queue, B never reaching the model. Were the wait not counted, B would wait
// for the place and be answered. The releases come after B's reply; A, held
// until then, is answered. Each of those orders has ~1.5 s to spare whatever
// the machine's speed.
TEST_F(ModelGateTest, TimeQueuedCountsAgainstTheModelTimeout) {
  start({{"max_concurrent", 1}, {"max_queue", 1}, {"timeout_s", 3}, {"attempt_timeout_s", 1.5},
         {"retries", 1}});
  mock_.script(json::array({{{"fault", "hold"}, {"text", "never sent: its attempt timed out"}},
                            {{"tool_call", {{"name", "distance"}, {"arguments", {{"class_a", "sofa"}, {"class_b", "tv"}}}}}},
                            {{"fault", "hold"}, {"text", "The distance is 4.2 m."}}}));
  const json routed = {{"scene_id", "apartment"},
                       {"question", "Measuring from the closest point of each object, what is the distance between "
                                    "the sofa and the tv (in meters)?"},
                       {"backbone", "mllm"},
                       {"routing", "model"},
                       {"include_evidence", false}};

  Outcome first, second;
  std::thread first_caller([&] { first = answer(routed); });
  ASSERT_TRUE(wait_for([&] { return mock_.held() == 1; }));
  std::thread second_caller([&] { second = answer(); });
  ASSERT_TRUE(wait_for([&] { return queued() == 1; }));
  second_caller.join();
  EXPECT_EQ(second.status, 504);
  EXPECT_EQ(second.type, "upstream_timeout");
  EXPECT_NE(second.message.find("waited in the queue"), std::string::npos) << second.message;
  EXPECT_EQ(mock_.chat_requests().size(), 3u) << "A's attempt, its retry and its second call; B none";
  mock_.release(2);  // the timed-out attempt's hold (no one listens) and A's second call
  first_caller.join();
  EXPECT_EQ(first.status, 200) << first.message;
}

}  // namespace
}  // namespace graft::testing
