// Model calls against their own limits, through the real graft-server binary
// and a real mock model server that answers slowly: calls beyond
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
  std::string retry_after;
};

class ModelGateTest : public ::testing::Test {
 protected:
  void start(const json& model_settings) {
    dir_ = make_temp_dir("model_gate");
    json model = model_settings;
    model["base_url"] = mock_.base_url();
    model["api_key_env"] = "GRAFT_TEST_UNSET_KEY";
    model["retries"] = 0;
    write_config(dir_ / "graft.json", {{"model", model}, {"server", {{"threads", 4}}}});
    server_ = std::make_unique<ServerProcess>(
        std::vector<std::string>{GRAFT_SERVER_BINARY, "--config", (dir_ / "graft.json").string(), "--scenes",
                                 kSampleScene, "--port", "0"},
        dir_ / "server.log");
    httplib::Client client("127.0.0.1", server_->port());
    ASSERT_TRUE(wait_until_ready(client)) << server_->log();
  }

  Outcome answer() {
    httplib::Client client("127.0.0.1", server_->port());
    client.set_read_timeout(kHangGuardS, 0);
    const auto result = client.Post("/v1/answer", kBevQuestion.dump(), "application/json");
    Outcome out;
    if (!result) return out;
    out.status = result->status;
    const json body = json::parse(result->body, nullptr, false);
    if (body.is_object() && body.contains("error")) out.type = body["error"].value("type", "");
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

  mock_model::MockProcess mock_;
  fs::path dir_;
  std::unique_ptr<ServerProcess> server_;
};

// 2 places, 2 in the queue, 8 callers: 4 answered, 4 refused at once with 429
// and Retry-After, none of the refused reaching the model; /health and a tool
// call are served while the model holds its two calls.
TEST_F(ModelGateTest, CallsBeyondTheQueueGetRateLimitedAndCheapRoutesStayServed) {
  start({{"max_concurrent", 2}, {"max_queue", 2}, {"timeout_s", 60}});
  mock_.set_default({{"fault", "delay"}, {"ms", 4000}, {"text", "(C) front-left."}});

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
  ASSERT_TRUE(wait_for([&] { return refused + answered == kCallers - 4; })) << server_->log();
  ASSERT_TRUE(wait_for([&] { return mock_.chat_requests().size() == 2; }));

  httplib::Client cheap("127.0.0.1", server_->port());
  cheap.set_read_timeout(kHangGuardS, 0);
  EXPECT_EQ(get(cheap, "/health").status, 200);
  const Reply count = post(cheap, "/v1/scenes/apartment/tools/count", json{{"class", "chair"}});
  EXPECT_EQ(count.status, 200) << count.raw;
  EXPECT_EQ(answered.load(), 0) << "the cheap routes were answered only after a model call ended";
  EXPECT_EQ(mock_.chat_requests().size(), 2u) << "the queued calls wait for a place";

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

// One place, timeout 2 s, a model taking 1.5 s: the second call waits 1.5 s
// for the place, which leaves it 0.5 s, too little: 504. Were the wait not
// counted it would get 3.5 s and its answer.
TEST_F(ModelGateTest, TimeQueuedCountsAgainstTheModelTimeout) {
  start({{"max_concurrent", 1}, {"max_queue", 1}, {"timeout_s", 2}, {"attempt_timeout_s", 2}});
  mock_.set_default({{"fault", "delay"}, {"ms", 1500}, {"text", "(C) front-left."}});

  Outcome first, second;
  std::thread first_caller([&] { first = answer(); });
  ASSERT_TRUE(wait_for([&] { return mock_.chat_requests().size() == 1; }));
  std::thread second_caller([&] { second = answer(); });
  first_caller.join();
  second_caller.join();
  EXPECT_EQ(first.status, 200);
  EXPECT_EQ(second.status, 504);
  EXPECT_EQ(second.type, "upstream_timeout");
}

}  // namespace
}  // namespace graft::testing
