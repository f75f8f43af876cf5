// The shared scene store (live.store "redis"): every replica commits its
// scene writes to one Redis and follows the writes of the others.
//
// Layout, under the prefix "graft:":
//   index          hash: scene id -> its state: "<counter>-<hash>" (a stored
//                  scene's version) or "deleted" (removed by the API, so a
//                  configured file no longer serves it either)
//   scene:<id>     hash: the version's parts, n and for i < n: v<i> (the
//                  version after part i), b<i> (the body as sent: the PUT's
//                  document or tar, then each appended frames body), t<i> ("1": tar)
//   counter:<id>   the id's last version counter (global, never reused)
//   changes:<db>   the channel each commit publishes "<id>\n<state>\n<store time>" on
// A commit is one Lua script: it checks the id's state against the one the
// writer built on (compare-and-set), takes the next counter, stores the parts
// and the index, and publishes, all at once; the writer replies after it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "settings_section.h"

struct redisContext;

namespace graft::server {

struct RedisStoreSettings {
  std::string host = "127.0.0.1";
  int port = 6379;
  int db = 0;
  std::string username;  // "" = the default user
  std::string password;  // from the environment (live.redis_password_env), never the config file
  double timeout_s = 2;        // connect and each command (live.store_timeout_s)
  double resync_s = 5;         // full comparison with the store (live.resync_s)
  double reconnect_max_s = 1;  // the reconnect backoff's cap (live.reconnect_max_s)

  // Reads "redis://[user@]host[:port][/db]". Throws graft::Error
  // (BadArgument) for another scheme, a password in the URL or a bad part.
  static RedisStoreSettings from_url(const std::string& url);
};

// The scene store's part of the config's "live" section: where the API's
// scenes live, and what /ready says of the store.
struct SceneStoreSettings {
  bool shared = false;             // live.store "redis" (every replica's), else "local" (this process's)
  RedisStoreSettings redis;        // live.redis_url and the timeouts; used when shared
  std::string redis_password_env;  // the variable the password is read from at start ("" = none)
  bool require_store = false;          // /ready waits for the store's first read
  bool ready_while_store_down = true;  // false: /ready is 503 while the store is down
};

// Reads the scene store's keys of `live` (the uploads and the allocator read the
// others). `max_scene_bytes` (the uploads' live.max_scene_bytes): a shared
// store holds a scene's body as one Redis value, so it refuses a larger limit.
SceneStoreSettings read_scene_store_settings(SettingsSection& live, std::uintmax_t max_scene_bytes);

class RedisSceneStore {
 public:
  static constexpr const char* kDeleted = "deleted";

  struct Part {
    std::string version;  // "<counter>-<hash>" after this part
    std::string body;
    bool tar = false;
  };
  // One id as stored: its state ("" = unknown to the store, kDeleted, or the
  // last part's version) and, for a stored scene, its parts.
  struct Record {
    std::string state;
    std::vector<Part> parts;
  };
  enum class Op { Put, Append, Remove };
  struct Commit {
    bool done = false;  // false: the id's state was not `expected`
    std::string state;  // done: the new state; else the current one
  };

  explicit RedisSceneStore(RedisStoreSettings settings);
  ~RedisSceneStore();  // stops following
  RedisSceneStore(const RedisSceneStore&) = delete;
  RedisSceneStore& operator=(const RedisSceneStore&) = delete;

  // Commits `op` when the id's state is `expected` ("" also matches
  // kDeleted). Put and Append store `body` as a part under the version
  // "<counter>-<hash>", the counter above the store's and `counter_floor`
  // (the version replaced here, maybe a file's). Throws Error StoreUnavailable when the store
  // cannot be reached or this replica does not follow it right now.
  Commit commit(Op op, const std::string& scene_id, const std::string& expected, std::uint64_t counter_floor,
                const std::string& hash, std::string_view body, bool tar);
  std::string state_of(const std::string& scene_id);
  Record fetch(const std::string& scene_id);
  std::map<std::string, std::string> states();  // every id the store knows

  // Follows the store on a thread of its own: `resync` after each
  // (re)connect and every resync_s, `changed` for each notice. Either may
  // throw Error StoreUnavailable; the connection is then made again, with
  // a backoff doubling up to reconnect_max_s.
  struct Listener {
    std::function<void(const std::string& scene_id, const std::string& state)> changed;
    std::function<void()> resync;
  };
  void follow(Listener listener);

  struct Status {
    bool up = false;  // subscribed and resynced since the last (re)connect
    std::uint64_t reconnects = 0;
    double lag_s = 0;  // the last notice's delay from its commit (the store's clock against ours)
    std::string error;  // why it is down
  };
  Status status() const;
  int retry_after_s() const;  // what a refused write tells its client

 private:
  struct ContextFree {
    void operator()(redisContext* context) const;
  };
  using Context = std::unique_ptr<redisContext, ContextFree>;

  Context connect() const;
  void run(Listener listener);
  void receive(redisContext& subscriber, const Listener& listener, double& next_resync_s);
  template <typename Use>
  auto with_commands(Use use);

  const RedisStoreSettings settings_;
  const std::string channel_;
  std::mutex command_mutex_;
  Context commands_;  // under command_mutex_; made again after a failure
  std::atomic<bool> up_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> reconnects_{0};
  std::atomic<std::int64_t> lag_us_{0};
  mutable std::mutex error_mutex_;
  std::string error_;  // under error_mutex_
  std::thread follower_;
};

}  // namespace graft::server
