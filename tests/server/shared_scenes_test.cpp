// Live scenes shared by replicas through a real redis-server (live.store
// redis): two and three graft-server processes on one Redis, each serving
// what another wrote under the version it returned, If-Match across
// replicas, Redis killed under traffic and back, a late replica, and a
// thousand replacements spread over three replicas while clients hammer them.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "fixtures.h"
#include "http_helpers.h"
#include "server_process.h"
#include "shared_data.h"

namespace graft::testing {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const char* const kRedisServer = "/usr/bin/redis-server";
const std::string kAdminKey = "shared-admin-key-1";
const httplib::Headers kAdmin = {{"Authorization", "Bearer " + kAdminKey}};

int free_port() {
  const int sock = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t length = sizeof addr;
  getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &length);
  close(sock);
  return ntohs(addr.sin_port);
}

bool accepts(int port) {
  const int sock = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = connect(sock, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  close(sock);
  return ok;
}

// Debian's redis-server on a free loopback port, its data in `dir` with
// every write fsynced to the append-only file (so a restart keeps them all).
class RedisServer {
 public:
  explicit RedisServer(fs::path dir) : dir_(std::move(dir)), port_(free_port()) { start(); }
  ~RedisServer() { kill(); }
  int port() const { return port_; }
  std::string url() const { return "redis://127.0.0.1:" + std::to_string(port_) + "/0"; }

  void start() {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string port = std::to_string(port_), dir = dir_.string(), log = (dir_ / "redis.log").string();
      execl(kRedisServer, kRedisServer, "--port", port.c_str(), "--bind", "127.0.0.1", "--dir", dir.c_str(),
            "--appendonly", "yes", "--appendfsync", "always", "--save", "", "--logfile", log.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!accepts(port_)) {
      if (std::chrono::steady_clock::now() > give_up) throw std::runtime_error("redis-server did not start");
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  fs::path dir_;
  int port_;
  int pid_ = -1;
};

#define GRAFT_REQUIRE_REDIS()                                                                  \
  do {                                                                                         \
    if (!fs::exists(kRedisServer)) {                                                           \
      if (running_in_ci()) FAIL() << "CI=true but " << kRedisServer << " is missing (apt-get install redis-server)"; \
      GTEST_SKIP() << kRedisServer << " is missing (apt-get install redis-server)";            \
    }                                                                                          \
  } while (0)

struct Replica {
  fs::path dir;
  std::unique_ptr<ServerProcess> server;
  std::unique_ptr<httplib::Client> client;
  int port() const { return server->port(); }
};

// A graft-server on `redis`, with one admin key, the test scene folder as its
// configured scenes and its own data directory.
Replica start_replica(const std::string& name, const RedisServer& redis, json live = json::object()) {
  Replica replica;
  replica.dir = make_temp_dir(name);
  std::ofstream(replica.dir / "admin.keys") << kAdminKey << "\n";
  const fs::path scenes = replica.dir / "scenes";
  fs::create_directories(scenes);
  write_scene_folder(scenes);
  live.update({{"data_dir", (replica.dir / "data").string()},
               {"store", "redis"},
               {"redis_url", redis.url()},
               {"max_scene_bytes", 1 << 26},
               {"reconnect_max_s", 0.2}});
  write_config(replica.dir / "graft.json",
               {{"server", {{"admin_keys_file", (replica.dir / "admin.keys").string()}}}, {"live", live}});
  replica.server = start_ready_server(replica.dir / "graft.json", scenes, replica.dir);
  replica.client = std::make_unique<httplib::Client>("127.0.0.1", replica.port());
  replica.client->set_read_timeout(30, 0);
  return replica;
}

Reply put(httplib::Client& client, const std::string& path, const std::string& body, httplib::Headers headers = kAdmin) {
  return to_reply(client.Put(path.c_str(), headers, body, "application/json"));
}

Reply del(httplib::Client& client, const std::string& path) { return to_reply(client.Delete(path.c_str(), kAdmin)); }

json moved_sofa(json scene, double dy) {
  for (auto& object : scene["objects"]) {
    if (object["id"] == "sofa_1") object["box"]["center"][1] = object["box"]["center"][1].get<double>() + dy;
  }
  return scene;
}

json without_version(json body) {
  body.erase("scene_version");
  return body;
}

std::string hash_of(const std::string& version) { return version.substr(version.find('-') + 1); }
long counter_of(const std::string& version) { return std::stol(version.substr(0, version.find('-'))); }

const json kDistance = {{"class_a", "table"}, {"class_b", "sofa"}};

// The version `scene` is served at ("" when it is not), polled until it is
// `wanted` or a generous deadline passes.
std::string await_version(httplib::Client& client, const std::string& scene, const std::string& wanted) {
  std::string now;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  do {
    const Reply r = get(client, "/v1/scenes/" + scene);
    now = r.status == 200 ? r.body.value("version", "") : "";
    if (now == wanted) return now;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  } while (std::chrono::steady_clock::now() < give_up);
  return now;
}

// A /metrics sample's value (-1: absent).
double metric(httplib::Client& client, const std::string& name) {
  const auto res = client.Get("/metrics");
  if (!res) return -1;
  std::smatch match;
  if (!std::regex_search(res->body, match, std::regex("\n" + name + " ([0-9.e+-]+)"))) return -1;
  return std::stod(match[1]);
}

TEST(SharedScenes, APutOnOneReplicaIsServedByTheOthersUnderItsVersion) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_put_redis"));
  Replica a = start_replica("shared_put_a", redis), b = start_replica("shared_put_b", redis),
          c = start_replica("shared_put_c", redis);

  const Reply created = put(*a.client, "/v1/scenes/kitchen", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  const std::string v1 = created.body["scene_version"];
  for (Replica* other : {&b, &c}) {
    EXPECT_EQ(await_version(*other->client, "kitchen", v1), v1);
    const auto tool = other->client->Post("/v1/scenes/kitchen/tools/distance", kDistance.dump(), "application/json");
    ASSERT_TRUE(tool);
    ASSERT_EQ(tool->status, 200) << tool->body;
    EXPECT_EQ(tool->get_header_value("X-Graft-Scene-Version"), v1);
  }
  const Reply on_a = post(*a.client, "/v1/scenes/kitchen/tools/distance", kDistance);
  EXPECT_EQ(post(*c.client, "/v1/scenes/kitchen/tools/distance", kDistance).body, on_a.body);

  // A replacement on B: a 200 naming A's version as the one it replaced,
  // then A and C serve B's version, whose counter the store gave.
  const Reply replaced = put(*b.client, "/v1/scenes/kitchen", moved_sofa(apartment_scene(), 0.5).dump());
  ASSERT_EQ(replaced.status, 200) << replaced.raw;
  const std::string v2 = replaced.body["scene_version"];
  EXPECT_EQ(counter_of(v2), counter_of(v1) + 1);
  for (Replica* other : {&a, &c}) EXPECT_EQ(await_version(*other->client, "kitchen", v2), v2);
  EXPECT_NE(post(*a.client, "/v1/scenes/kitchen/tools/distance", kDistance).body["result"], on_a.body["result"]);

  // The configured scenes stay each replica's own, under their file.
  std::map<std::string, std::string> owners;
  const Reply list = get(*b.client, "/v1/scenes");
  for (const auto& scene : list.body["scenes"]) owners[scene["id"]] = scene["owner"];
  EXPECT_EQ(owners["kitchen"], "api");
  EXPECT_EQ(owners["test_apartment"], "file");
  EXPECT_EQ(metric(*c.client, "graft_scene_store_up"), 1);
}

TEST(SharedScenes, ConcurrentIfMatchPutsOnTwoReplicasOneWinsOneIs412) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_match_redis"));
  Replica a = start_replica("shared_match_a", redis), b = start_replica("shared_match_b", redis);
  const Reply created = put(*a.client, "/v1/scenes/door", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  std::string current = created.body["scene_version"];
  for (int round = 0; round < 10; ++round) {
    Reply replies[2];
    std::thread writers[2];
    for (int i = 0; i < 2; ++i) {
      writers[i] = std::thread([&, i] {
        httplib::Client client("127.0.0.1", (i == 0 ? a : b).port());
        client.set_read_timeout(30, 0);
        replies[i] = put(client, "/v1/scenes/door", moved_sofa(apartment_scene(), 0.1 * (2 * round + i + 1)).dump(),
                         {{"Authorization", "Bearer " + kAdminKey}, {"If-Match", "\"" + current + "\""}});
      });
    }
    for (auto& writer : writers) writer.join();
    const int won = replies[0].status == 200 ? 0 : 1;
    ASSERT_EQ(replies[won].status, 200) << replies[0].raw << "\n" << replies[1].raw;
    expect_error(replies[1 - won], 412, "precondition_failed_error", "If-Match");
    current = replies[won].body["scene_version"];
    for (Replica* replica : {&a, &b}) ASSERT_EQ(await_version(*replica->client, "door", current), current);
  }
}

TEST(SharedScenes, ADeleteOnOneReplicaIsA404OnTheOther) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_delete_redis"));
  Replica a = start_replica("shared_delete_a", redis), b = start_replica("shared_delete_b", redis);
  const Reply created = put(*a.client, "/v1/scenes/gone", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  const std::string v1 = created.body["scene_version"];
  ASSERT_EQ(await_version(*b.client, "gone", v1), v1);
  const Reply deleted = del(*b.client, "/v1/scenes/gone");
  ASSERT_EQ(deleted.status, 200) << deleted.raw;
  EXPECT_EQ(deleted.body["scene_version"], v1);
  EXPECT_EQ(await_version(*a.client, "gone", ""), "");
  expect_error(post(*a.client, "/v1/scenes/gone/tools/distance", kDistance), 404, "not_found_error", "gone");
  expect_error(del(*a.client, "/v1/scenes/gone"), 404, "not_found_error", "gone");

  // A file's scene deleted on B (taken over) is gone from A too.
  ASSERT_EQ(del(*b.client, "/v1/scenes/test_apartment?take_over=true").status, 200);
  EXPECT_EQ(await_version(*a.client, "test_apartment", ""), "");
  // An id that comes back continues its counter.
  const Reply again = put(*a.client, "/v1/scenes/gone", apartment_scene().dump());
  ASSERT_EQ(again.status, 201) << again.raw;
  EXPECT_GT(counter_of(again.body["scene_version"]), counter_of(v1));
}

TEST(SharedScenes, FramesAppendedOnOneReplicaRankIdenticallyOnAnother) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_frames_redis"));
  Replica a = start_replica("shared_frames_a", redis), c = start_replica("shared_frames_c", redis);
  const Reply created = put(*a.client, "/v1/scenes/stream", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  ASSERT_EQ(await_version(*c.client, "stream", created.body["scene_version"]), created.body["scene_version"]);
  std::string version;
  for (int batch = 0; batch < 3; ++batch) {
    const auto appended = c.client->Post("/v1/scenes/stream/frames", kAdmin,
                                         json{{"frames", next_frames(2 + 2 * batch, 2)}}.dump(), "application/json");
    ASSERT_TRUE(appended);
    ASSERT_EQ(appended->status, 200) << appended->body;
    version = json::parse(appended->body)["scene_version"];
  }
  ASSERT_EQ(await_version(*a.client, "stream", version), version);
  EXPECT_EQ(get(*a.client, "/v1/scenes/stream/frames").body["frames"].size(), 8u);
  for (const json& ask : {json{{"classes", {"sofa"}}, {"k", 5}}, json{{"classes", {"table", "stove"}}, {"k", 5}}}) {
    const Reply on_c = post(*c.client, "/v1/scenes/stream/frames/rank", ask);
    const Reply on_a = post(*a.client, "/v1/scenes/stream/frames/rank", ask);
    ASSERT_EQ(on_c.status, 200) << on_c.raw;
    EXPECT_EQ(on_a.body, on_c.body);
    EXPECT_EQ(on_a.body["scene_version"], version);
  }
}

TEST(SharedScenes, RedisKilledUnderTrafficThenBackEveryReplicaConverges) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_fault_redis"));
  // B asks for /ready to follow the store; A keeps the default (ready while reads serve).
  Replica a = start_replica("shared_fault_a", redis),
          b = start_replica("shared_fault_b", redis, {{"ready_while_store_down", false}});
  const Reply created = put(*a.client, "/v1/scenes/live", apartment_scene().dump());
  ASSERT_EQ(created.status, 201) << created.raw;
  const std::string v1 = created.body["scene_version"];
  ASSERT_EQ(await_version(*b.client, "live", v1), v1);

  std::atomic<bool> reading{true};
  std::atomic<int> reads{0}, failed_reads{0};
  std::vector<std::thread> clients;
  for (int t = 0; t < 8; ++t) {
    clients.emplace_back([&, t] {
      httplib::Client client("127.0.0.1", (t % 2 ? a : b).port());
      client.set_read_timeout(30, 0);
      while (reading) {
        const Reply r = post(client, "/v1/scenes/live/tools/distance", kDistance);
        (r.status == 200 ? reads : failed_reads)++;
      }
    });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  redis.kill();
  // Writes are refused as soon as a replica sees the store gone.
  for (Replica* replica : {&a, &b}) {
    Reply refused;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    do {
      const auto res = replica->client->Put("/v1/scenes/live", kAdmin, moved_sofa(apartment_scene(), 0.3).dump(),
                                            "application/json");
      ASSERT_TRUE(res);
      refused = to_reply(res);
      if (res->status == 503) {
        EXPECT_EQ(res->get_header_value("Retry-After"), "1");
      }
    } while (refused.status != 503 && std::chrono::steady_clock::now() < give_up);
    expect_error(refused, 503, "store_unavailable_error", "scene store");
    // The follower may learn of the loss a moment after a write did.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (metric(*replica->client, "graft_scene_store_up") != 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    EXPECT_EQ(metric(*replica->client, "graft_scene_store_up"), 0);
  }
  EXPECT_EQ(get(*a.client, "/ready").status, 200) << "ready stays 200 while the store is down";
  expect_error(get(*b.client, "/ready"), 503, "unavailable_error", "scene store");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int reads_while_down = reads.load();
  redis.start();  // the same port and append-only file: every acknowledged write is back

  // Every replica follows the store again, then writes work on each.
  std::string last = v1;
  for (Replica* replica : {&a, &b}) {
    Reply written;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    do {
      written = put(*replica->client, "/v1/scenes/live", moved_sofa(apartment_scene(), replica == &a ? 0.2 : 0.4).dump(),
                    {{"Authorization", "Bearer " + kAdminKey}, {"If-Match", last}});
      if (written.status == 503) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    } while (written.status == 503 && std::chrono::steady_clock::now() < give_up);
    ASSERT_EQ(written.status, 200) << written.raw;
    EXPECT_EQ(counter_of(written.body["scene_version"]), counter_of(last) + 1) << "the counter survived the restart";
    last = written.body["scene_version"];
  }
  EXPECT_EQ(get(*b.client, "/ready").status, 200);
  for (Replica* replica : {&a, &b}) {
    EXPECT_EQ(await_version(*replica->client, "live", last), last);
    EXPECT_GE(metric(*replica->client, "graft_scene_store_reconnects_total"), 1);
    EXPECT_EQ(metric(*replica->client, "graft_scene_store_up"), 1);
  }
  reading = false;
  for (auto& client : clients) client.join();
  EXPECT_EQ(failed_reads.load(), 0);
  EXPECT_GT(reads_while_down, 0);
}

TEST(SharedScenes, AReplicaStartedAfterAHundredWritesServesAllOfThem) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_late_redis"));
  Replica a = start_replica("shared_late_a", redis), b = start_replica("shared_late_b", redis);
  std::map<std::string, std::string> versions;
  for (int i = 0; i < 100; ++i) {
    const std::string id = "scene-" + std::to_string(i % 40);
    const Reply written = put(*(i % 2 ? a : b).client, "/v1/scenes/" + id, moved_sofa(apartment_scene(), 0.01 * i).dump());
    ASSERT_TRUE(written.status == 200 || written.status == 201) << written.raw;
    versions[id] = written.body["scene_version"];
  }
  const auto appended = a.client->Post("/v1/scenes/scene-3/frames", kAdmin, json{{"frames", next_frames(2, 2)}}.dump(),
                                       "application/json");
  ASSERT_TRUE(appended);
  ASSERT_EQ(appended->status, 200) << appended->body;
  versions["scene-3"] = get(*a.client, "/v1/scenes/scene-3").body["version"];
  ASSERT_EQ(del(*b.client, "/v1/scenes/scene-7").status, 200);
  versions.erase("scene-7");

  Replica late = start_replica("shared_late_c", redis);  // ready only once it has read the store
  for (const auto& [id, version] : versions) EXPECT_EQ(get(*late.client, "/v1/scenes/" + id).body["version"], version) << id;
  expect_error(get(*late.client, "/v1/scenes/scene-7"), 404, "not_found_error", "scene-7");
  EXPECT_EQ(post(*late.client, "/v1/scenes/scene-3/frames/rank", json{{"classes", {"sofa"}}}).body,
            post(*a.client, "/v1/scenes/scene-3/frames/rank", json{{"classes", {"sofa"}}}).body);
}

TEST(SharedScenes, AThousandReplacementsOverThreeReplicasUnderEightHammeringClients) {
  GRAFT_REQUIRE_REDIS();
  RedisServer redis(make_temp_dir("shared_hammer_redis"));
  Replica replicas[3] = {start_replica("shared_hammer_a", redis), start_replica("shared_hammer_b", redis),
                         start_replica("shared_hammer_c", redis)};
  const std::string contents[2] = {apartment_scene().dump(), moved_sofa(apartment_scene(), 0.4).dump()};
  std::map<std::string, json> expected;  // content hash -> the distance reply
  for (const auto& content : contents) {
    const Reply written = put(*replicas[0].client, "/v1/scenes/live", content);
    ASSERT_TRUE(written.status == 200 || written.status == 201) << written.raw;
    expected[hash_of(written.body["scene_version"])] =
        without_version(post(*replicas[0].client, "/v1/scenes/live/tools/distance", kDistance).body);
  }
  ASSERT_EQ(expected.size(), 2u);
  for (auto& replica : replicas) ASSERT_EQ(post(*replica.client, "/v1/scenes/live/tools/distance", kDistance).status, 200);

  std::atomic<bool> writing{true};
  std::atomic<int> checked{0}, failures{0};
  std::vector<std::string> problems(8);
  std::vector<std::set<std::string>> seen(8);
  std::vector<std::thread> clients;
  for (int t = 0; t < 8; ++t) {
    clients.emplace_back([&, t] {
      std::vector<std::unique_ptr<httplib::Client>> hammers;
      for (auto& replica : replicas) {
        hammers.push_back(std::make_unique<httplib::Client>("127.0.0.1", replica.port()));
        hammers.back()->set_read_timeout(30, 0);
      }
      for (int i = 0; writing; ++i) {
        const Reply r = post(*hammers[(i + t) % 3], "/v1/scenes/live/tools/distance", kDistance);
        const std::string version = r.body.is_object() ? r.body.value("scene_version", "") : "";
        const auto it = expected.find(version.empty() ? "" : hash_of(version));
        if (r.status != 200 || it == expected.end() || without_version(r.body) != it->second) {
          if (failures++ == 0) problems[t] = std::to_string(r.status) + " " + r.raw.substr(0, 300);
          continue;
        }
        seen[t].insert(version);
        ++checked;
      }
    });
  }
  std::string last;
  for (int i = 0; i < 1000; ++i) {
    const Reply written = put(*replicas[i % 3].client, "/v1/scenes/live", contents[i % 2]);
    if (written.status != 200) {
      ADD_FAILURE() << "replacement " << i << ": " << written.raw;
      break;
    }
    const std::string version = written.body["scene_version"];
    if (!last.empty()) {
      EXPECT_GT(counter_of(version), counter_of(last)) << "versions out of order";
    }
    last = version;
  }
  for (auto& replica : replicas) EXPECT_EQ(await_version(*replica.client, "live", last), last);
  writing = false;
  for (auto& client : clients) client.join();
  std::set<std::string> versions_seen;
  for (const auto& s : seen) versions_seen.insert(s.begin(), s.end());
  EXPECT_EQ(failures.load(), 0) << [&] { std::string all; for (const auto& p : problems) all += p + "\n"; return all; }();
  EXPECT_GT(checked.load(), 1000);
  EXPECT_GT(versions_seen.size(), 10u) << "the clients saw too few versions to tell a swap from none";
  std::printf("%d replies checked, %zu versions seen\n", checked.load(), versions_seen.size());
}

}  // namespace
}  // namespace graft::testing
