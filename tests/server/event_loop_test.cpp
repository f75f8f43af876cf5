// The event loop (server/http/reactor.h) through the real binary and raw
// sockets: connections that are idle, silent or trickling a byte a second
// never keep a fresh client waiting and all still work afterwards; the
// per-address cap; the header deadline; and the graceful drain on SIGTERM
// with model calls in flight.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>

#include <atomic>
#include <memory>
#include <thread>
#include <vector>

#include "fixtures.h"
#include "http_helpers.h"
#include "mock_process.h"
#include "raw_connection.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kHealth = "GET /health HTTP/1.1\r\nHost: localhost\r\n\r\n";
const std::string kGetStudio = "GET /v1/scenes/test_studio HTTP/1.1\r\nHost: localhost\r\n\r\n";

bool is_status(const std::string& head, int status) {
  return head.rfind("HTTP/1.1 " + std::to_string(status) + " ", 0) == 0;
}

std::vector<std::string> server_args(const fs::path& dir, const std::string& scenes) {
  return {GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes", scenes, "--port", "0"};
}

// The fixture scenes and a config with `server` settings merged in.
std::unique_ptr<ServerProcess> start_server(const fs::path& dir, const json& server_settings) {
  fs::create_directories(dir / "scenes");
  write_scene_folder(dir / "scenes");
  write_config(dir / "graft.json",
               {{"server", server_settings}, {"model", {{"max_concurrent", 1}, {"max_queue", 0}}}});
  auto server = std::make_unique<ServerProcess>(server_args(dir, (dir / "scenes").string()), dir / "log");
  httplib::Client probe("127.0.0.1", server->port());
  probe.set_keep_alive(false);
  if (!wait_until_ready(probe)) throw std::runtime_error("the server never got ready:\n" + server->log());
  return server;
}

// This process holds thousands of sockets: the soft limit goes to the hard one.
bool allow_descriptors(rlim_t wanted) {
  rlimit limit{};
  getrlimit(RLIMIT_NOFILE, &limit);
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_NOFILE, &limit);
  getrlimit(RLIMIT_NOFILE, &limit);
  return limit.rlim_cur >= wanted;
}

// With 4 workers and keep-alive 300 s, 1,000 idle keep-alive connections,
// 500 that never sent a byte and 200 trickling a request a byte a second are
// held at once; a fresh client is answered (long before any of their
// timeouts), and then every held connection is answered too.
TEST(EventLoop, HeldConnectionsNeverKeepAFreshClientWaiting) {
  constexpr int kIdle = 1000, kSilent = 500, kTrickling = 200;
  ASSERT_TRUE(allow_descriptors(2 * (kIdle + kSilent + kTrickling) + 64))
      << "the open-file limit is too low for this test (ulimit -n)";
  const fs::path dir = make_temp_dir("event-loop-held");
  const auto server = start_server(dir, {{"threads", 4},
                                         {"keep_alive_timeout_s", 300},
                                         {"header_timeout_s", 300},
                                         {"read_timeout_s", 300}});
  std::vector<std::unique_ptr<RawConnection>> idle, silent, trickling;
  for (int i = 0; i < kIdle; ++i) {
    idle.push_back(std::make_unique<RawConnection>(server->port()));
    ASSERT_TRUE(idle.back()->send_text(kHealth));
    ASSERT_TRUE(is_status(idle.back()->read_response().first, 200)) << "idle " << i;
  }
  for (int i = 0; i < kSilent; ++i) {
    silent.push_back(std::make_unique<RawConnection>(server->port()));
    ASSERT_TRUE(silent.back()->connected());
  }
  for (int i = 0; i < kTrickling; ++i) trickling.push_back(std::make_unique<RawConnection>(server->port()));
  // A byte a second to each trickling client, never the whole request.
  std::atomic<bool> stop{false};
  std::atomic<std::size_t> sent{0};
  std::thread trickle([&] {
    while (!stop && sent + 1 < kHealth.size()) {
      for (auto& c : trickling) c->send_text(kHealth.substr(sent, 1));
      ++sent;
      for (int i = 0; i < 10 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  while (sent < 2) std::this_thread::sleep_for(std::chrono::milliseconds(10));

  RawConnection fresh(server->port());
  fresh.set_wait_ms(30000);
  ASSERT_TRUE(fresh.send_text(kGetStudio));
  const auto [head, body] = fresh.read_response();
  EXPECT_TRUE(is_status(head, 200)) << "the fresh client was not answered: " << head;

  stop = true;
  trickle.join();
  for (std::size_t i = 0; i < trickling.size(); ++i) {
    ASSERT_TRUE(trickling[i]->send_text(kHealth.substr(sent)));
    ASSERT_TRUE(is_status(trickling[i]->read_response().first, 200)) << "trickling " << i;
  }
  for (std::size_t i = 0; i < idle.size(); ++i) {
    ASSERT_TRUE(idle[i]->send_text(kHealth));
    ASSERT_TRUE(is_status(idle[i]->read_response().first, 200)) << "idle " << i << " after the fresh client";
  }
  for (std::size_t i = 0; i < silent.size(); ++i) {
    ASSERT_TRUE(silent[i]->send_text(kHealth));
    ASSERT_TRUE(is_status(silent[i]->read_response().first, 200)) << "silent " << i;
  }
}

// Two connections from one address are held; a third gets 429 with
// Retry-After naming server.max_connections_per_address, and the two held
// ones still serve.
TEST(EventLoop, PerAddressCapRefusesTheConnectionBeyondIt) {
  const fs::path dir = make_temp_dir("event-loop-per-address");
  const auto server = start_server(dir, {{"max_connections_per_address", 2}});
  RawConnection first(server->port()), second(server->port());
  ASSERT_TRUE(first.send_text(kHealth));
  ASSERT_TRUE(is_status(first.read_response().first, 200));
  ASSERT_TRUE(second.send_text(kHealth));
  ASSERT_TRUE(is_status(second.read_response().first, 200));

  RawConnection third(server->port());
  const auto [head, body] = third.read_response();
  EXPECT_TRUE(is_status(head, 429)) << head;
  EXPECT_NE(head.find("Retry-After: "), std::string::npos) << head;
  EXPECT_NE(body.find("server.max_connections_per_address"), std::string::npos) << body;
  EXPECT_EQ(third.drain_until_closed(), 0) << "the refused connection is closed";

  ASSERT_TRUE(first.send_text("GET /metrics HTTP/1.1\r\nHost: localhost\r\n\r\n"));
  const auto [metrics_head, metrics] = first.read_response();
  ASSERT_TRUE(is_status(metrics_head, 200)) << metrics_head;
  EXPECT_NE(metrics.find("graft_http_connections_refused_total{setting=\"server.max_connections_per_address\"} 1"),
            std::string::npos)
      << metrics;
  ASSERT_TRUE(second.send_text(kHealth));
  EXPECT_TRUE(is_status(second.read_response().first, 200));
}

// A request head sent in part and never finished is refused once
// server.header_timeout_s passes, with a 400 naming the setting, and the
// deadline is counted on /metrics.
TEST(EventLoop, HeadThatNeverEndsIsRefusedNamingTheHeaderDeadline) {
  const fs::path dir = make_temp_dir("event-loop-header-deadline");
  const auto server = start_server(dir, {{"header_timeout_s", 1}, {"read_timeout_s", 60}});
  RawConnection slow(server->port());
  ASSERT_TRUE(slow.send_text("GET /health HTTP/1.1\r\nHost: local"));
  const auto [head, body] = slow.read_response();
  EXPECT_TRUE(is_status(head, 400)) << head;
  EXPECT_NE(body.find("server.header_timeout_s"), std::string::npos) << body;
  EXPECT_NE(head.find("Connection: close"), std::string::npos) << head;

  httplib::Client client("127.0.0.1", server->port());
  const Reply metrics = get(client, "/metrics");
  EXPECT_NE(metrics.raw.find("graft_http_connections_closed_total{setting=\"server.header_timeout_s\"} 1"),
            std::string::npos)
      << metrics.raw;
}

// SIGTERM with 50 model calls in flight (the mock model holds every reply
// until the test has seen the drain begin): /ready turns 503 while the server
// still accepts, every call gets its full answer, nothing is reset, and the
// process exits 0.
TEST(EventLoop, DrainAnswersEveryRequestInFlightThenExitsZero) {
  constexpr int kCalls = 50;
  // A thread per call and more: the model client keeps its connections open,
  // and each kept connection holds one of the mock's threads while idle.
  mock_model::MockProcess mock({"--threads", "64"});
  mock.set_default({{"fault", "hold"}, {"text", "(C) front-left."}});
  const fs::path dir = make_temp_dir("event-loop-drain");
  write_config(dir / "graft.json",
               {{"server", {{"threads", 4}, {"drain_grace_s", 2}, {"drain_timeout_s", 60}}},
                {"model",
                 {{"base_url", mock.base_url()},
                  {"api_key_env", "GRAFT_TEST_UNSET_KEY"},
                  {"retries", 0},
                  {"timeout_s", 60},
                  {"max_concurrent", kCalls},
                  {"max_queue", 0}}}});
  ServerProcess server(server_args(dir, std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json"), dir / "log");
  {
    httplib::Client probe("127.0.0.1", server.port());
    ASSERT_TRUE(wait_until_ready(probe)) << server.log();
  }
  const json question = sample_bev_question();
  std::vector<int> statuses(kCalls, 0);
  std::vector<std::string> bodies(kCalls);
  std::vector<std::thread> callers;
  for (int i = 0; i < kCalls; ++i) {
    callers.emplace_back([&, i] {
      httplib::Client client("127.0.0.1", server.port());
      client.set_read_timeout(60, 0);
      const auto result = client.Post("/v1/answer", question.dump(), "application/json");
      if (result) {
        statuses[i] = result->status;
        bodies[i] = result->body;
      }
    });
  }
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (mock.chat_requests().size() < static_cast<std::size_t>(kCalls)) {
    ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "the calls never all reached the model\n" << server.log();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  ASSERT_EQ(kill(server.pid(), SIGTERM), 0);
  httplib::Client probe("127.0.0.1", server.port());
  probe.set_read_timeout(30, 0);
  // The signal reaches the server's watcher thread a moment after kill()
  // returns: ask until the drain shows (the calls in flight wait for it).
  Reply ready = get(probe, "/ready");
  const auto drain_seen_by = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (ready.status == 200 && std::chrono::steady_clock::now() < drain_seen_by) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ready = get(probe, "/ready");
  }
  EXPECT_EQ(ready.status, 503) << "/ready during the drain: " << ready.raw;
  EXPECT_EQ(mock.held(), kCalls) << "a call was answered before the drain began";

  mock.release(kCalls);
  for (auto& caller : callers) caller.join();
  for (int i = 0; i < kCalls; ++i) {
    EXPECT_EQ(statuses[i], 200) << "call " << i << ": " << bodies[i];
    const json body = json::parse(bodies[i], nullptr, false);
    EXPECT_TRUE(body.is_object() && body.contains("answer")) << "call " << i << ": " << bodies[i];
  }
  EXPECT_EQ(server.stop(SIGTERM, 60), 0) << server.log();
  EXPECT_NE(server.log().find("graft-server: stopped"), std::string::npos) << server.log();
}

}  // namespace
}  // namespace graft::testing
