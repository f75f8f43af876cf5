// Retry-After as upstreams really send it (huge, negative, garbage, an
// HTTP-date), against the real mock-model-server process: the wait never
// overflows into a burst of retries, and a wait that cannot fit in what is
// left of the call's deadline ends the call at once with the upstream's status.
#include <gtest/gtest.h>

// Before the mock (httplib brings resolv.h, whose _res macro breaks Eigen).
#include "wire/wire.h"
#include "common/error.h"
#include "model/chat_client.h"
#include "mock_suite.h"

using graft::Error;
using graft::ErrorKind;
using graft::model::ChatClient;
using graft::model::ChatRequest;
using graft::model::ClientConfig;
using graft::model::ContentPart;
using nlohmann::json;

namespace {

class RetryAfterTest : public mock_model::MockSuite<RetryAfterTest> {
 protected:
  // backoff_max_ms caps only our own backoff: a server's Retry-After is
  // waited as sent, so the header's size decides whether a retry can fit.
  static ClientConfig config(long backoff_max_ms) {
    ClientConfig c;
    c.base_url = mock_->base_url();
    c.model = "test-vlm";
    c.connect_timeout_s = 1;
    c.attempt_timeout_s = 5;
    c.timeout_s = 3;
    c.retries = 5;
    c.backoff_base_s = 0.001;
    c.backoff_max_s = backoff_max_ms / 1000.0;
    return c;
  }

  static ChatRequest question() {
    ChatRequest request;
    request.user = {ContentPart::text("Which?")};
    return request;
  }

  static json rate_limited(const json& retry_after) {
    return {{"fault", "status"}, {"status", 429}, {"retry_after", retry_after}, {"message", "slow down"}};
  }

};

}  // namespace

TEST_F(RetryAfterTest, WaitsBeyondTheDeadlineEndTheCallAtOnceWithTheUpstreamStatus) {
  const std::vector<json> too_long = {json(9223372036854775807LL), json("9223372036854775807"),
                                      json("99999999999999999999999999"), json("3600"),
                                      json("Fri, 31 Dec 9999 23:59:59 GMT")};
  for (const json& retry_after : too_long) {
    mock_->reset();
    mock_->set_default(rate_limited(retry_after));
    try {
      ChatClient(config(600000)).complete(question());
      ADD_FAILURE() << "no error for Retry-After " << retry_after;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Upstream) << retry_after;
      EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream) << retry_after;
      EXPECT_EQ(graft::wire::to_json(e.details())["attempts"], 1) << retry_after;
      EXPECT_EQ(graft::wire::to_json(e.details())["upstream_status"], 429) << retry_after;
      const std::string message = e.what();
      EXPECT_NE(message.find("HTTP 429"), std::string::npos) << message;
      EXPECT_NE(message.find("slow down"), std::string::npos) << message;
      EXPECT_NE(message.find("Retry-After"), std::string::npos) << message;
    }
    EXPECT_EQ(mock_->chat_requests().size(), 1u) << "retried despite Retry-After " << retry_after;
  }
}

TEST_F(RetryAfterTest, UnusableValuesFallBackToTheBackoff) {
  // Negative, fractional, glued to text, empty, not a date: as if absent, so
  // the 1 ms backoff applies, not a wait read from the garbage.
  for (const std::string retry_after : {"-5", "1.5", "12abc", "", "soon", "Fri, 99 Foo 2026 99:99:99 GMT"}) {
    mock_->reset();
    mock_->script(json::array({rate_limited(retry_after), {{"text", "B"}}}));
    const auto reply = ChatClient(config(600000)).complete(question());
    EXPECT_EQ(reply.text, "B") << "'" << retry_after << "'";
    EXPECT_EQ(reply.attempts, 2) << "'" << retry_after << "'";
  }
}

TEST_F(RetryAfterTest, HttpDatesAreSecondsFromNow) {
  // A date in the past means: retry now.
  mock_->script(json::array({rate_limited("Wed, 21 Oct 2015 07:28:00 GMT"), {{"text", "C"}}}));
  const auto reply = ChatClient(config(600000)).complete(question());
  EXPECT_EQ(reply.text, "C");
  EXPECT_EQ(reply.attempts, 2);
}
