// The one mapping from failures to HTTP: each error kind's status and type,
// a refused request byte as a 400 naming the field, and anything unexpected
// (a stray nlohmann::json exception above all) as a 500 that carries the
// request id instead of blaming the client.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/json_input.h"
#include "error_mapping.h"

namespace graft::server {
namespace {

using nlohmann::json;

template <typename Exception>
std::pair<httplib::Response, json> sent(const Exception& thrown, const std::string& request_id = "req-1") {
  httplib::Response res;
  try {
    throw thrown;
  } catch (...) {
    send_exception(res, std::current_exception(), request_id);
  }
  return {res, json::parse(res.body)};
}

TEST(ErrorMapping, EachKindHasItsStatusAndType) {
  const std::vector<std::tuple<ErrorKind, int, const char*>> expected = {
      {ErrorKind::BadArgument, 400, "invalid_request_error"},
      {ErrorKind::Unauthenticated, 401, "authentication_error"},
      {ErrorKind::NotPermitted, 403, "permission_error"},
      {ErrorKind::NotFound, 404, "not_found_error"},
      {ErrorKind::Conflict, 409, "conflict_error"},
      {ErrorKind::VersionMismatch, 412, "precondition_failed_error"},
      {ErrorKind::TooLarge, 413, "payload_too_large"},
      {ErrorKind::UnsupportedEncoding, 415, "unsupported_media_type_error"},
      {ErrorKind::Unparseable, 422, "unprocessable_error"},
      {ErrorKind::RateLimited, 429, "rate_limit_error"},
      {ErrorKind::HeadersTooLarge, 431, "header_fields_too_large_error"},
      {ErrorKind::Internal, 500, "server_error"},
      {ErrorKind::Upstream, 502, "upstream_error"},
      {ErrorKind::Unavailable, 503, "unavailable_error"},
      {ErrorKind::StoreUnavailable, 503, "store_unavailable_error"},
      {ErrorKind::UpstreamTimeout, 504, "upstream_timeout"},
      {ErrorKind::DiskFull, 507, "insufficient_storage_error"},
  };
  for (const auto& [kind, status, type] : expected) {
    const auto [res, body] = sent(Error(kind, "it failed", Details{{"field", "/k"}}));
    EXPECT_EQ(res.status, status) << type;
    EXPECT_EQ(body, json({{"error", {{"code", status}, {"type", type}, {"message", "it failed"},
                                     {"details", {{"field", "/k"}}}}}}))
        << type;
  }
}

TEST(ErrorMapping, RetryAfterAndTheAuthenticationChallengeGoInHeaders) {
  const auto [limited, limited_body] = sent(Error(ErrorKind::RateLimited, "busy", Details{{"retry_after_s", 3}}));
  EXPECT_EQ(limited.get_header_value("Retry-After"), "3");
  const auto [refused, refused_body] = sent(Error(ErrorKind::Unauthenticated, "no key"));
  EXPECT_EQ(refused.get_header_value("WWW-Authenticate"), "Bearer realm=\"graft\"");
  EXPECT_FALSE(refused_body["error"].contains("details"));
}

// Details hold a few plain kinds; the body writes each as the JSON value it
// is (JSON text as the value it holds), names in JSON's sorted order.
TEST(ErrorMapping, DetailsOfEveryKindAreWrittenAsTheirJsonValues) {
  const Details details = {
      {"text", "a chair"},
      {"negative", -3},
      {"unsigned", static_cast<size_t>(7)},
      {"ratio", 0.5},
      {"flag", true},
      {"names", std::vector<std::string>{"chair_1", "chair_2"}},
      {"waits_ms", std::vector<long>{100, 200}},
      {"call", Details{{"name", "count"}, {"arguments", JsonText{R"({"class":"chair","k":2})"}}}},
      {"not_json", JsonText{"{cut"}},
  };
  const auto [res, body] = sent(Error(ErrorKind::Upstream, "it failed", details));
  EXPECT_EQ(body["error"]["details"],
            json::parse(R"({"call":{"arguments":{"class":"chair","k":2},"name":"count"},"flag":true,
                            "names":["chair_1","chair_2"],"negative":-3,"not_json":"{cut","ratio":0.5,
                            "text":"a chair","unsigned":7,"waits_ms":[100,200]})"));
  EXPECT_NE(res.body.find(R"("details":{"call":{"arguments":{"class":"chair","k":2},"name":"count"},"flag":true,)"),
            std::string::npos)
      << res.body;
}

TEST(ErrorDetails, ANameSetTwiceKeepsItsLastValue) {
  Details details = {{"field", "/k"}, {"field", "/options"}};
  details.set("field", "/graft/k");
  ASSERT_EQ(details.entries().size(), 1u);
  ASSERT_NE(details.find("field"), nullptr);
  EXPECT_EQ(*details.find("field")->text(), "/graft/k");
  EXPECT_EQ(details.find("missing"), nullptr);
}

// MCP's tools/call returns the reply as a value; REST sends the same one.
TEST(ErrorMapping, TheReplyValueIsWhatRestSends) {
  const Error busy(ErrorKind::RateLimited, "busy", Details{{"retry_after_s", 2}});
  std::exception_ptr thrown;
  try {
    throw busy;
  } catch (...) {
    thrown = std::current_exception();
  }
  const ErrorReply reply = exception_reply(thrown, "req-9");
  httplib::Response res;
  send_exception(res, thrown, "req-9");
  EXPECT_EQ(reply.status, 429);
  EXPECT_EQ(res.status, reply.status);
  EXPECT_EQ(json::parse(res.body), reply.body);
  ASSERT_EQ(reply.headers.size(), 1u);
  EXPECT_EQ(reply.headers.front(), std::make_pair(std::string("Retry-After"), std::string("2")));
  EXPECT_EQ(res.get_header_value("Retry-After"), "2");
}

TEST(ErrorMapping, ARefusedRequestByteIsA400NamingTheField) {
  const auto [res, body] = sent(json_input::InputError("/options/2", "must be a string, got number"));
  EXPECT_EQ(res.status, 400);
  EXPECT_EQ(body["error"]["type"], "invalid_request_error");
  EXPECT_EQ(body["error"]["message"], "/options/2: must be a string, got number");
  EXPECT_EQ(body["error"]["details"]["field"], "/options/2");
}

// Request bodies reach the handlers through the bounded reader, so a JSON
// exception that escapes one is the server misreading its own values: a 500
// the client can quote by its request id, never a 400 and never the library's
// message.
TEST(ErrorMapping, AStrayJsonExceptionIsA500CarryingTheRequestId) {
  json value = json::array();
  std::exception_ptr type_error;
  try {
    static_cast<void>(value.at("key"));
  } catch (...) {
    type_error = std::current_exception();
  }
  std::exception_ptr parse_error;
  try {
    static_cast<void>(json::parse("{"));
  } catch (...) {
    parse_error = std::current_exception();
  }
  for (const auto& error : {type_error, parse_error}) {
    ASSERT_TRUE(error);
    httplib::Response res;
    send_exception(res, error, "5f0c2a9e");
    const json body = json::parse(res.body);
    EXPECT_EQ(res.status, 500);
    EXPECT_EQ(body, json({{"error", {{"code", 500}, {"type", "server_error"}, {"message", "internal server error"},
                                     {"details", {{"request_id", "5f0c2a9e"}}}}}}));
  }
}

TEST(ErrorMapping, AnyOtherUnexpectedExceptionIsA500CarryingTheRequestId) {
  const auto [res, body] = sent(std::logic_error("a broken invariant"), "abc");
  EXPECT_EQ(res.status, 500);
  EXPECT_EQ(body["error"]["details"]["request_id"], "abc");
  EXPECT_EQ(body["error"]["message"], "internal server error");
}

TEST(ErrorMapping, MethodNotAllowedSaysWhatIsAllowed) {
  const auto [res, body] = sent(MethodNotAllowed("method PUT is not allowed on /v1/scenes", "GET, OPTIONS"));
  EXPECT_EQ(res.status, 405);
  EXPECT_EQ(res.get_header_value("Allow"), "GET, OPTIONS");
  EXPECT_EQ(body["error"]["type"], "method_not_allowed_error");
}

}  // namespace
}  // namespace graft::server
