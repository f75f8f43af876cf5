// The real graft-server under real connection patterns: many clients at once,
// keep-alive limits, an idle connection, the connection cap, a client that
// never reads its reply, and the access log switched off.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <memory>
#include <fstream>
#include <thread>
#include <vector>

#include "fixtures.h"
#include "http_helpers.h"
#include "raw_connection.h"
#include "server_process.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kHangGuardMs = RawConnection::kHangGuardMs;

std::vector<std::string> server_args(const fs::path& dir) {
  return {GRAFT_SERVER_BINARY, "--config", (dir / "graft.json").string(), "--scenes",
          (dir / "scenes").string(), "--port", "0"};
}

// The fixture scenes and a config with `server` settings merged in, and one
// model place, so the pool is server.threads + 1 workers.
void prepare(const fs::path& dir, const json& server_settings) {
  fs::create_directories(dir / "scenes");
  write_scene_folder(dir / "scenes");
  write_config(dir / "graft.json",
               {{"server", server_settings}, {"model", {{"max_concurrent", 1}, {"max_queue", 0}}}});
}

size_t occurrences(const std::string& text, const std::string& needle) {
  size_t n = 0;
  for (size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

const std::string kGetStudio = "GET /v1/scenes/test_studio HTTP/1.1\r\nHost: localhost\r\n\r\n";

// 8 clients with 30 requests each against 5 workers: every reply is the right
// one for its own request, and the access log holds every request once.
TEST(ServerConnections, ConcurrentClientsEachGetTheirOwnCorrectReplies) {
  const fs::path dir = make_temp_dir("concurrent");
  prepare(dir, {{"threads", 4}});
  ServerProcess server(server_args(dir), dir / "log");
  {
    httplib::Client probe("127.0.0.1", server.port());
    ASSERT_TRUE(wait_until_ready(probe)) << server.log();
  }
  constexpr int kClients = 8, kRounds = 10;
  std::atomic<int> wrong{0};
  std::vector<std::string> failures(kClients);
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      httplib::Client client("127.0.0.1", server.port());
      client.set_keep_alive(c % 2 == 0);  // half reuse one connection, half connect each time
      client.set_read_timeout(kHangGuardMs / 1000, 0);
      auto fail = [&](const std::string& what, const Reply& r) {
        ++wrong;
        if (failures[c].empty()) failures[c] = what + ": " + std::to_string(r.status) + " " + r.raw;
      };
      for (int i = 0; i < kRounds; ++i) {
        // Table and sofa face each other across a 1.55 m gap (fixtures.h).
        const Reply distance = post(client, "/v1/scenes/test_apartment/tools/distance",
                                    json{{"class_a", "table"}, {"class_b", "sofa"}});
        if (distance.status != 200 || std::abs(distance.body["result"]["distance"].get<double>() - 1.55) > 1e-9)
          fail("distance", distance);
        const Reply count =
            post(client, "/v1/scenes/test_studio/tools/count", json{{"class", "night stand"}});
        if (count.status != 200 || count.body["result"]["classes"][0]["count"] != 2 ||
            count.body["result"]["classes"][0]["instance_ids"] != json{"ns_1", "ns_2"})
          fail("count", count);
        const Reply scene = get(client, "/v1/scenes/test_studio");
        if (scene.status != 200 || scene.body["objects"] != 3) fail("scene", scene);
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(wrong.load(), 0);
  for (const auto& f : failures) EXPECT_EQ(f, "");

  // The log is buffered; a clean stop writes all of it.
  ASSERT_EQ(server.stop(SIGTERM, 20), 0) << server.log();
  const std::string log = server.log();
  EXPECT_EQ(occurrences(log, "POST /v1/scenes/test_apartment/tools/distance 200"), size_t{kClients * kRounds});
  EXPECT_EQ(occurrences(log, "POST /v1/scenes/test_studio/tools/count 200"), size_t{kClients * kRounds});
  EXPECT_EQ(occurrences(log, "GET /v1/scenes/test_studio 200"), size_t{kClients * kRounds});
}

// keep_alive_max_count = 3: three requests share one connection, the third
// reply says it is the last and the server closes.
TEST(ServerConnections, KeepAliveServesUpToTheMaxCountOnOneConnection) {
  const fs::path dir = make_temp_dir("keep-alive");
  prepare(dir, {{"keep_alive_max_count", 3}, {"keep_alive_timeout_s", 30}});
  ServerProcess server(server_args(dir), dir / "log");
  httplib::Client probe("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(probe)) << server.log();

  RawConnection connection(server.port());
  ASSERT_TRUE(connection.connected());
  for (int i = 1; i <= 3; ++i) {
    ASSERT_TRUE(connection.send_text(kGetStudio)) << "request " << i;
    const auto [head, body] = connection.read_response();
    ASSERT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << "request " << i << ": " << head;
    EXPECT_EQ(json::parse(body, nullptr, false)["objects"], 3) << body;
    EXPECT_EQ(head.find("Connection: close") != std::string::npos, i == 3) << "request " << i << ":\n" << head;
  }
  EXPECT_EQ(connection.drain_until_closed(), 0) << "the connection stays open after the last request";
}

// An idle keep-alive connection is closed by the server (keep_alive_timeout_s),
// so idle clients do not hold their connections forever.
TEST(ServerConnections, IdleKeepAliveConnectionIsClosedByTheServer) {
  const fs::path dir = make_temp_dir("keep-alive-idle");
  prepare(dir, {{"keep_alive_timeout_s", 1}, {"threads", 1}});
  ServerProcess server(server_args(dir), dir / "log");
  httplib::Client probe("127.0.0.1", server.port());
  ASSERT_TRUE(wait_until_ready(probe)) << server.log();

  RawConnection idle(server.port());
  ASSERT_TRUE(idle.send_text(kGetStudio));
  const auto [head, body] = idle.read_response();
  ASSERT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << head;
  EXPECT_EQ(head.find("Connection: close"), std::string::npos) << "kept alive at first";
  EXPECT_EQ(idle.drain_until_closed(), 0);
  EXPECT_EQ(get(probe, "/v1/scenes/test_studio").status, 200);
}

// server.max_connections 3, three idle keep-alive connections, a fourth
// client: the connection idle longest is closed to make room and the newer
// idle ones stay open and usable. With none idle (each has a request half
// sent), a new client gets 503 with Retry-After naming the setting, and the
// held ones are answered when their requests complete.
TEST(ServerConnections, ConnectionCapClosesTheLongestIdleFirstThenRefuses) {
  const fs::path dir = make_temp_dir("connection-cap");
  prepare(dir, {{"threads", 2}, {"keep_alive_timeout_s", 600}, {"max_connections", 3}});
  ServerProcess server(server_args(dir), dir / "log");
  {
    httplib::Client probe("127.0.0.1", server.port());
    probe.set_keep_alive(false);
    ASSERT_TRUE(wait_until_ready(probe)) << server.log();
  }
  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 3; ++i) {
    idle.push_back(std::make_unique<RawConnection>(server.port()));
    ASSERT_TRUE(idle.back()->send_text(kGetStudio));
    const auto [head, body] = idle.back()->read_response();
    ASSERT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << "idle " << i << ": " << head;
  }

  auto fresh = std::make_unique<RawConnection>(server.port());
  ASSERT_TRUE(fresh->send_text(kGetStudio));
  const auto [head, body] = fresh->read_response();
  EXPECT_EQ(head.rfind("HTTP/1.1 200", 0), 0u) << "the new client was not served: " << head;
  EXPECT_EQ(idle[0]->drain_until_closed(), 0) << "the longest idle connection is the one closed";
  ASSERT_TRUE(idle[2]->send_text(kGetStudio));
  EXPECT_EQ(idle[2]->read_response().first.rfind("HTTP/1.1 200", 0), 0u) << "the newest idle one still serves";

  // None idle: each held connection has a request whose head the server has
  // read (its 100 Continue says so) and whose body is still to come.
  std::vector<RawConnection*> busy = {idle[1].get(), idle[2].get(), fresh.get()};
  for (RawConnection* c : busy) {
    ASSERT_TRUE(c->send_text("POST /health HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\n"
                             "Content-Length: 2\r\nExpect: 100-continue\r\n\r\n"));
    ASSERT_EQ(c->read_response().first.rfind("HTTP/1.1 100 Continue", 0), 0u);
  }
  RawConnection refused(server.port());
  const auto [refused_head, refused_body] = refused.read_response();
  EXPECT_EQ(refused_head.rfind("HTTP/1.1 503", 0), 0u) << refused_head;
  EXPECT_NE(refused_head.find("Retry-After: "), std::string::npos) << refused_head;
  EXPECT_NE(refused_head.find("Connection: close"), std::string::npos) << refused_head;
  EXPECT_NE(refused_body.find("server.max_connections"), std::string::npos) << refused_body;
  EXPECT_EQ(json::parse(refused_body)["error"]["type"], "unavailable_error") << refused_body;
  for (RawConnection* c : busy) {
    ASSERT_TRUE(c->send_text("{}"));
    EXPECT_EQ(c->read_response().first.rfind("HTTP/1.1 405", 0), 0u) << "the held request is answered";
  }
  ASSERT_TRUE(fresh->send_text("GET /metrics HTTP/1.1\r\nHost: localhost\r\n\r\n"));
  const std::string metrics = fresh->read_response().second;
  EXPECT_NE(metrics.find("graft_http_connections_refused_total{setting=\"server.max_connections\"} 1"),
            std::string::npos)
      << metrics;
  EXPECT_NE(metrics.find("graft_http_connections_closed_total{setting=\"server.max_connections\"} 1"),
            std::string::npos)
      << metrics;
}

// A client that asks for a large reply and never reads it: once the socket
// buffers are full the rest waits in the server, write_timeout_s ends it, the
// connection is closed with the reply cut short, and other clients are served.
TEST(ServerConnections, ClientThatNeverReadsIsCutOffByTheWriteTimeout) {
  const fs::path dir = make_temp_dir("write-timeout");
  prepare(dir, {{"write_timeout_s", 1}, {"threads", 1}});
  // A 24 MiB frame image: far more than loopback socket buffers hold.
  constexpr long kImageBytes = 24L << 20;
  fs::create_directories(dir / "scenes" / "frames");
  {
    std::ofstream image(dir / "scenes" / "frames" / "0.jpg", std::ios::binary);
    const std::string chunk(1 << 20, '\xAB');
    for (long written = 0; written < kImageBytes; written += chunk.size()) image << chunk;
  }
  ServerProcess server(server_args(dir), dir / "log");
  httplib::Client probe("127.0.0.1", server.port());
  probe.set_read_timeout(kHangGuardMs / 1000, 0);
  ASSERT_TRUE(wait_until_ready(probe)) << server.log();

  RawConnection stalled(server.port(), /*receive_buffer=*/4096);
  ASSERT_TRUE(stalled.send_text("GET /v1/scenes/test_apartment/frames/0/image HTTP/1.1\r\nHost: localhost\r\n\r\n"));
  // The write deadline passes while the client reads nothing: the server
  // counts the close on /metrics (and serves others meanwhile).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(kHangGuardMs);
  while (get(probe, "/metrics").raw.find("graft_http_connections_closed_total{setting=\"server.write_timeout_s\"} 1") ==
         std::string::npos) {
    ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "the stalled connection was never closed by the write deadline";
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(get(probe, "/v1/scenes/test_studio").status, 200);
  const long received = stalled.drain_until_closed();
  EXPECT_GE(received, 0) << "the server never closed the stalled connection";
  EXPECT_LT(received, kImageBytes) << "the whole reply went out: the client was not stalled";
}

// access_log: false writes no request lines; true (the default) writes one
// per request, so the check can fail.
TEST(ServerConnections, AccessLogFalseWritesNoRequestLines) {
  for (const bool enabled : {true, false}) {
    const fs::path dir = make_temp_dir(enabled ? "access-log-on" : "access-log-off");
    prepare(dir, {{"access_log", enabled}});
    ServerProcess server(server_args(dir), dir / "log");
    httplib::Client client("127.0.0.1", server.port());
    ASSERT_TRUE(wait_until_ready(client)) << server.log();
    ASSERT_EQ(get(client, "/v1/scenes/test_studio").status, 200);
    ASSERT_EQ(get(client, "/v1/scenes/nowhere").status, 404);
    ASSERT_EQ(server.stop(SIGTERM, 20), 0) << server.log();
    const std::string log = server.log();
    EXPECT_EQ(log.find("GET /v1/scenes/test_studio 200") != std::string::npos, enabled) << log;
    EXPECT_EQ(log.find("GET /v1/scenes/nowhere 404") != std::string::npos, enabled) << log;
    EXPECT_EQ(log.find("GET /ready") != std::string::npos, enabled) << log;
  }
}

}  // namespace
}  // namespace graft::testing
